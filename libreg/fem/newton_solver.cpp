#include "fem/newton_solver.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "fem/tangent_stiffness.h"
#ifdef BRAINSHIFT_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace brainshift {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// SPD direct solver with an indefinite fallback; the symbolic analysis is done once.
class SparseSolver {
 public:
  /// Cholesky of K. When K is not positive definite (away from a stable equilibrium),
  /// Cholesky of K + σ diag|K| with growing σ (a descent direction for the line search);
  /// as a last resort, if allowIndefinite, LDLᵀ of K itself.
  bool factorize(const Eigen::SparseMatrix<double>& K, bool allowIndefinite) {
    shifted_ = false;
#ifdef BRAINSHIFT_HAVE_CHOLMOD
    if (!useLdlt_) {
      if (!llt_) {
        llt_ = std::make_unique<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>>();
        llt_->cholmod().print = 0;  // "not positive definite" is an expected outcome here
        llt_->analyzePattern(K);
      }
      llt_->factorize(K);
      if (llt_->info() == Eigen::Success) {
        lastLlt_ = true;
        return true;
      }
      for (double sigma : {1e-3, 1e-2, 1e-1, 1.0}) {
        Eigen::SparseMatrix<double> Ks = K;  // lower triangle: the diagonal leads each column
        for (int c = 0; c < Ks.outerSize(); ++c) {
          double& d = Ks.valuePtr()[Ks.outerIndexPtr()[c]];
          d += sigma * std::abs(d);
        }
        llt_->factorize(Ks);
        if (llt_->info() == Eigen::Success) {
          lastLlt_ = true;
          shifted_ = true;
          ++shifts_;
          return true;
        }
      }
      if (!allowIndefinite) return false;
      useLdlt_ = true;  // K is indefinite (e.g. compressive geometric stiffness): LDLᵀ from now on
    }
#endif
    (void)allowIndefinite;
    if (!ldltAnalyzed_) {
      ldlt_.analyzePattern(K);
      ldltAnalyzed_ = true;
    }
    ldlt_.factorize(K);
    lastLlt_ = false;
    usedLdlt_ = true;
    return ldlt_.info() == Eigen::Success;
  }
  int shifts() const { return shifts_; }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
#ifdef BRAINSHIFT_HAVE_CHOLMOD
    if (lastLlt_) return llt_->solve(b);
#endif
    return ldlt_.solve(b);
  }
  /// Try the Cholesky factorisation again (K may be positive definite again at a new load step).
  void preferCholesky() { useLdlt_ = false; }
  const char* name() const {
#ifdef BRAINSHIFT_HAVE_CHOLMOD
    return usedLdlt_ ? "CHOLMOD supernodal LLT + SimplicialLDLT fallback" : "CHOLMOD supernodal LLT";
#else
    return "SimplicialLDLT";
#endif
  }

 private:
#ifdef BRAINSHIFT_HAVE_CHOLMOD
  std::unique_ptr<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>> llt_;
#endif
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt_;
  bool ldltAnalyzed_ = false, lastLlt_ = false, usedLdlt_ = false, useLdlt_ = false, shifted_ = false;
  int shifts_ = 0;
};

struct Timers {
  double assemble = 0, factorize = 0, solve = 0, force = 0;
};
}  // namespace

SolveReport solveNewton(const FeModel& model, const BoundaryConditions& bc, Eigen::Matrix3Xd& u,
                        const NewtonOptions& opt) {
  const auto tStart = Clock::now();
  SolveReport rep;
  const DofConstraints dofs = resolveBoundaryConditions(model, bc);
  const int N = model.nodeCount(), ndof = 3 * N;
  u.setZero(3, N);
  TangentStiffness T(model, dofs);
  const std::vector<int>& freeOf = T.freeIndex();
  const int nf = T.freeCount();
  SparseSolver solver;
  ForceWorkspace ws = model.makeWorkspace();
  Eigen::Matrix3Xd f(3, N), fp(3, N), fm(3, N);
  Timers tm;
  rep.timings.push_back({"setup", since(tStart)});

  // --- frictionless contact: penalty + augmented Lagrangian multipliers -------------
  const ContactConstraint& contact = opt.contact;
  const int nc = contact.surface ? static_cast<int>(contact.nodes.size()) : 0;
  std::vector<double> mult(static_cast<std::size_t>(nc), 0.0);  // λ_i, µN
  double kPenalty = 0;                                           // µN/mm
  const Eigen::Matrix3Xd& X0 = model.referencePositions();
  auto contactPressure = [&](int k, const Eigen::Matrix3Xd& x, SurfaceQuery& q) {
    const int i = contact.nodes[k];
    q = contact.surface->query(X0.col(i) + x.col(i));
    return std::max(0.0, mult[k] + kPenalty * q.signedDistance);
  };
  auto force = [&](const Eigen::Matrix3Xd& x, Eigen::Matrix3Xd& out) {
    const auto t0 = Clock::now();
    const ForceCheck c = model.internalForce(x, out, ws);
    SurfaceQuery q;
    for (int k = 0; k < nc; ++k) {
      const double p = contactPressure(k, x, q);
      if (p > 0) out.col(contact.nodes[k]) += p * q.normal;
    }
    tm.force += since(t0);
    return c;
  };
  // Free part of (λ f_ext − f_int).
  auto residual = [&](double lam, const Eigen::Matrix3Xd& fint) {
    Eigen::VectorXd r(nf);
    for (int i = 0; i < ndof; ++i)
      if (freeOf[i] >= 0) r[freeOf[i]] = lam * dofs.load.data()[i] - fint.data()[i];
    return r;
  };
  auto addFree = [&](Eigen::Matrix3Xd& x, const Eigen::VectorXd& d, double s) {
    for (int i = 0; i < ndof; ++i)
      if (freeOf[i] >= 0) x.data()[i] += s * d[freeOf[i]];
  };
  auto energy = [&](double lam, const Eigen::Matrix3Xd& x) {
    double e = model.strainEnergy(x) - lam * (dofs.load.array() * x.array()).sum();
    SurfaceQuery q;
    for (int k = 0; k < nc; ++k) {
      const double p = contactPressure(k, x, q);
      e += p * p / (2 * kPenalty);
    }
    return e;
  };
  double lam = 0, dlam = 1.0 / std::max(1, opt.initialLoadSteps);
  auto factorAt = [&](const Eigen::Matrix3Xd& x) {
    auto t0 = Clock::now();
    T.assemble(x);
    // contact: k n nᵀ on the free DOFs of active nodes (lower triangle; the node's 3×3
    // block is in the pattern)
    Eigen::SparseMatrix<double> Kc;
    if (nc > 0) {
      Kc = T.matrix();
      SurfaceQuery q;
      for (int k = 0; k < nc; ++k) {
        if (!(contactPressure(k, x, q) > 0)) continue;
        const int i = contact.nodes[k];
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) {
            const int fa = freeOf[3 * i + a], fb = freeOf[3 * i + b];
            if (fa >= 0 && fb >= 0 && fa >= fb) Kc.coeffRef(fa, fb) += kPenalty * q.normal[a] * q.normal[b];
          }
      }
    }
    tm.assemble += since(t0);
    t0 = Clock::now();
    // Away from a stable equilibrium K can be indefinite: first cut the load step; accept
    // an indefinite factorisation only once the increment is already small.
    const bool ok = solver.factorize(nc > 0 ? Kc : T.matrix(), dlam <= 1.0 / 32);
    tm.factorize += since(t0);
    if (!ok && opt.verbose) std::fprintf(stderr, "Newton: tangent not positive definite (load increment %.4g)\n", dlam);
    return ok;
  };
  auto solveK = [&](const Eigen::VectorXd& b) {
    const auto t0 = Clock::now();
    Eigen::VectorXd x = solver.solve(b);
    tm.solve += since(t0);
    return x;
  };
  const double extent = (model.referencePositions().rowwise().maxCoeff() - model.referencePositions().rowwise().minCoeff()).maxCoeff();
  // Absolute force floor: the nodal force of a 1e-6 strain on a typical element, so that a
  // problem with no load at all is recognised as converged.
  double modulus = 0;
  for (const auto& r : model.regions()) modulus = std::max(modulus, smallStrainModuli(r.material).pWave());
  const double hTypical = std::cbrt(model.elementVolume(model.elementCount() / 2));
  const double forceFloor = 1e-6 * modulus * hTypical * hTypical;
  kPenalty = opt.contactPenalty * modulus * hTypical;
  int contactUpdates = 0, activeNodes = 0;
  double penetration = 0;
  // After a converged step: largest penetration; updates the multipliers when it is above
  // the tolerance (returns true when the step is accepted).
  auto contactAccepted = [&](const Eigen::Matrix3Xd& x) {
    penetration = 0;
    activeNodes = 0;
    SurfaceQuery q;
    std::vector<double> p(static_cast<std::size_t>(nc));
    for (int k = 0; k < nc; ++k) {
      p[k] = contactPressure(k, x, q);
      penetration = std::max(penetration, q.signedDistance);
      activeNodes += p[k] > 0;
    }
    if (penetration <= opt.contactTolerance) return true;
    mult = p;
    ++contactUpdates;
    return false;
  };

  int iterations = 0, steps = 0;
  double lastDu = 0, lastR = 0;
  SolveStatus status = SolveStatus::Converged;
  int inverted = -1;
  while (lam < 1.0) {
    const double target = std::min(1.0, lam + dlam);
    const Eigen::Matrix3Xd uStart = u;
    const std::vector<double> multStart = mult;
    bool ok = true, converged = false;
    inverted = -1;  // an element that inverted in a trial state of this attempt
    solver.preferCholesky();
    double firstR = -1;  // residual at the first iteration of this attempt
    int cuts = 0;        // consecutive line-search cuts below s = 1/4
    int it = 0;
    // --- tangent predictor ---
    Eigen::Matrix3Xd dc = Eigen::Matrix3Xd::Zero(3, N);
    for (int i : dofs.constrainedDofs) dc.data()[i] = (target - lam) * dofs.value.data()[i];
    ForceCheck chk = force(u, f);
    ok = chk.invertedElement < 0 && factorAt(u);
    if (ok) {
      Eigen::VectorXd rhs = residual(target, f);
      const double dcMax = dc.cwiseAbs().maxCoeff();
      if (dcMax > 0) {  // K_fc δu_c by a central difference of f_int along δu_c
        const double h = 1e-7 * extent / dcMax;
        force(u + h * dc, fp);
        force(u - h * dc, fm);
        // residual(0, ·) = −f_int,f, so (f_int(u+hδc) − f_int(u−hδc))_f = residual(0, fm) − residual(0, fp)
        rhs -= (residual(0.0, fm) - residual(0.0, fp)) / (2 * h);
      }
      const Eigen::VectorXd du = solveK(rhs);
      // move constrained DOFs, then free DOFs; back off if the predictor inverts an element
      double s = 1.0;
      for (int k = 0; k <= opt.maxLineSearchHalvings; ++k, s *= 0.5) {
        Eigen::Matrix3Xd trial = u + dc;
        addFree(trial, du, s);
        chk = force(trial, f);
        if (chk.invertedElement < 0 && f.allFinite()) {
          u = trial;
          lastDu = s * du.cwiseAbs().maxCoeff();
          break;
        }
        if (chk.invertedElement >= 0) inverted = chk.invertedElement;
        if (k == opt.maxLineSearchHalvings) {
          ok = false;
          inverted = chk.invertedElement;
        }
      }
    } else if (chk.invertedElement >= 0) {
      inverted = chk.invertedElement;
    }
    // --- Newton iterations at λ = target (repeated after each contact multiplier update) ---
    for (int aug = 0; ok; ++aug) {
      while (ok && it < opt.maxIterationsPerStep) {
        const Eigen::VectorXd r = residual(target, f);
        double scale = std::max(target * dofs.load.cwiseAbs().maxCoeff(), f.cwiseAbs().maxCoeff());
        scale = std::max(scale, forceFloor);
        lastR = r.size() ? r.cwiseAbs().maxCoeff() : 0.0;
        if (lastR <= opt.residualTolerance * scale && (it > 0 || lastR <= 1e-13 * scale) &&
            (lastDu <= opt.displacementTolerance || lastR <= 1e-13 * scale)) {
          converged = true;
          break;
        }
        // Give up early on an attempt that does not converge (cheaper than a full budget).
        if (firstR < 0) firstR = lastR;
        if ((it >= 4 && lastR > firstR) || cuts >= 3) {
          ok = false;
          break;
        }
        if (!factorAt(u)) {
          ok = false;
          break;
        }
        const Eigen::VectorXd du = solveK(r);
        ++it;
        // line search: full step if it reduces the residual; else Armijo on the energy
        const double slope = -r.dot(du);
        Eigen::Matrix3Xd trial = u;
        addFree(trial, du, 1.0);
        chk = force(trial, f);
        if (chk.invertedElement >= 0) inverted = chk.invertedElement;
        bool accepted = chk.invertedElement < 0 && f.allFinite() && residual(target, f).norm() < r.norm();
        double s = 1.0;
        if (!accepted) {
          const double phi0 = energy(target, u);
          for (int k = 0; k < opt.maxLineSearchHalvings && !accepted; ++k) {
            if (k > 0) {
              s *= 0.5;
              trial = u;
              addFree(trial, du, s);
              chk = force(trial, f);
            }
            if (chk.invertedElement >= 0) inverted = chk.invertedElement;
            if (chk.invertedElement >= 0 || !f.allFinite()) continue;
            accepted = slope < 0 ? energy(target, trial) <= phi0 + 1e-4 * s * slope : true;
          }
        }
        if (!accepted) {
          ok = false;
          break;
        }
        u = trial;
        lastDu = s * du.cwiseAbs().maxCoeff();
        cuts = s < 0.25 ? cuts + 1 : 0;
        if (opt.verbose)
          std::fprintf(stderr, "Newton λ=%.4f it %d: |r| %.3e (scale %.3e), |du| %.3e, s %.3g\n", target, it, lastR, scale,
                       lastDu, s);
      }
      if (!converged || nc == 0 || contactAccepted(u)) break;
      if (aug + 1 >= opt.maxContactUpdates) {
        converged = false;
        break;
      }
      converged = false;  // iterate again with the updated multipliers
      force(u, f);        // f includes the contact forces of the new multipliers
      iterations += it;
      it = 0;
      firstR = -1;
      cuts = 0;
      lastDu = 1e300;
    }
    iterations += it;
    if (converged) {
      lam = target;
      ++steps;
      if (it <= 4) dlam = std::min(1.0, dlam * 2);
    } else {
      u = uStart;
      mult = multStart;
      dlam *= 0.5;
      if (dlam < opt.minLoadIncrement) {
        // Failing because trial states invert elements: the load drives an element to inversion.
        status = inverted >= 0 ? SolveStatus::InvertedElement : (ok ? SolveStatus::MaxIterations : SolveStatus::Diverged);
        break;
      }
    }
  }
  rep.status = status;
  rep.iterations = iterations;
  rep.errorEstimate = lastDu;
  {
    const ForceCheck c = force(u, f);
    rep.minJ = c.minJ;
    const Eigen::VectorXd r = residual(status == SolveStatus::Converged ? 1.0 : lam, f);
    rep.residual = r.size() ? r.cwiseAbs().maxCoeff() : 0.0;
  }
  if (status == SolveStatus::InvertedElement && inverted >= 0) {
    rep.invertedElement = inverted;
    const Eigen::VectorXi n = model.elementNodes(inverted);
    rep.invertedPosition.setZero();
    for (int a = 0; a < 4; ++a) rep.invertedPosition += model.referencePositions().col(n[a]) / 4;
  }
  rep.timings.push_back({"assemble", tm.assemble});
  rep.timings.push_back({"factorize", tm.factorize});
  rep.timings.push_back({"solve", tm.solve});
  rep.timings.push_back({"force", tm.force});
  std::ostringstream os;
  os << "Newton: " << toString(status) << " after " << iterations << " iterations in " << steps
     << " load steps (reached load " << lam << "), last |du| " << lastDu << " mm, residual " << rep.residual
     << " uN, min J " << rep.minJ << ", " << solver.name();
  if (solver.shifts()) os << " (" << solver.shifts() << " shifted factorisations)";
  if (nc > 0)
    os << "; contact: " << activeNodes << " of " << nc << " nodes active, max penetration " << penetration << " mm after "
       << contactUpdates << " multiplier updates";
  rep.message = os.str();
  if (opt.verbose) std::fprintf(stderr, "%s\n", rep.message.c_str());
  return rep;
}

}  // namespace brainshift
