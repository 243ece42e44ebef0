#include "fem/newton_solver.h"

#include <omp.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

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
  /// threads: OpenMP (and so OpenMP-BLAS) threads of the numeric factorisation; 0 = one
  /// below kThreadedFactorFlops per factorisation, all above.
  explicit SparseSolver(int threads) : threads_(threads) {}
  static constexpr double kThreadedFactorFlops = 1e12;
  /// Symbolic analysis of K's pattern (once): CHOLMOD's fill-reducing ordering and its
  /// prediction of the factor, bytes of numeric values (NaN without CHOLMOD; +inf when the
  /// analysis itself ran out of memory).
  double analyze(const Eigen::SparseMatrix<double>& K) {
#ifdef BRAINSHIFT_HAVE_CHOLMOD
    if (!llt_) {
      // Supernodal for large factors. Simplicial when CHOLMOD's own rule says so (flops /
      // nnz(L) below supernodal_switch, which Eigen's supernodal wrapper bypasses) or
      // when the factorisation is small (< 1e8 flops, tens of ms simplicial): there the
      // many small BLAS calls of the supernodal method cost more than the flops, and
      // their threads far more when other processes compete for the cores.
      llt_ = std::make_unique<Cholmod>();
      llt_->cholmod().print = 0;  // "not positive definite" is an expected outcome here
      llt_->setMode(Eigen::CholmodSupernodalLLt);
      llt_->analyzePattern(K);
      const cholmod_common& cm = llt_->cholmod();
      flops_ = cm.fl;
      simplicial_ = cm.fl < 1e8 || cm.fl < cm.supernodal_switch * cm.lnz;
      if (simplicial_) {
        llt_->setMode(Eigen::CholmodSimplicialLLt);
        llt_->analyzePattern(K);
      }
      // values (+ row indices, simplicial); a supernodal factor stores its dense blocks.
      // A lower bound of what the factorisation allocates (integer arrays, workspace).
      const cholmod_factor* L = llt_->factor();
      if (!L || llt_->cholmod().status < CHOLMOD_OK) {
        factorBytes_ = std::numeric_limits<double>::infinity();  // the analysis itself ran out of memory
        outOfMemory_ = true;
      } else {
        factorBytes_ = L->is_super ? 8.0 * static_cast<double>(L->xsize) : 12.0 * llt_->cholmod().lnz;
      }
    }
#else
    (void)K;
#endif
    return factorBytes_;
  }
  double flops() const { return flops_; }
  double factorBytes() const { return factorBytes_; }  ///< the prediction of analyze()
  /// CHOLMOD ran out of memory (analysis or numeric factorisation): the factor is unusable.
  bool outOfMemory() const { return outOfMemory_; }
  int factorThreads() const { return usedThreads_; }  ///< threads of the last factorisation (0: none yet)

  // CHOLMOD's numeric factorisation under omp_set_num_threads(threads_) (OpenBLAS's OpenMP
  // build takes its thread count from it), restored afterwards.
#ifdef BRAINSHIFT_HAVE_CHOLMOD
  void factorizeWithThreads(const Eigen::SparseMatrix<double>& K) {
    const int saved = omp_get_max_threads();
    usedThreads_ = threads_ > 0 ? threads_ : (flops_ < kThreadedFactorFlops ? 1 : saved);
    omp_set_num_threads(usedThreads_);
    llt_->factorize(K);
    omp_set_num_threads(saved);
    // Eigen reports Success unless CHOLMOD found a non-positive pivot; out of memory shows only here.
    if (llt_->cholmod().status == CHOLMOD_OUT_OF_MEMORY) outOfMemory_ = true;
  }
#endif

  /// Cholesky of K. When K is not positive definite (away from a stable equilibrium),
  /// Cholesky of K + σ diag|K| with growing σ (a descent direction for the line search);
  /// as a last resort, if allowIndefinite, LDLᵀ of K itself.
  bool factorize(const Eigen::SparseMatrix<double>& K, bool allowIndefinite) {
    shifted_ = false;
#ifdef BRAINSHIFT_HAVE_CHOLMOD
    if (!useLdlt_) {
      analyze(K);
      if (outOfMemory_) return false;
      factorizeWithThreads(K);
      if (outOfMemory_) return false;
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
        factorizeWithThreads(Ks);
        if (outOfMemory_) return false;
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
    const char* llt = simplicial_ ? "CHOLMOD simplicial LLT" : "CHOLMOD supernodal LLT";
    if (!usedLdlt_) return llt;
    return simplicial_ ? "CHOLMOD simplicial LLT + SimplicialLDLT fallback" : "CHOLMOD supernodal LLT + SimplicialLDLT fallback";
#else
    return "SimplicialLDLT";
#endif
  }

 private:
#ifdef BRAINSHIFT_HAVE_CHOLMOD
  // Eigen's wrapper, with its symbolic factor readable (for the memory prediction).
  struct Cholmod : Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> {
    const cholmod_factor* factor() const { return m_cholmodFactor; }
  };
  std::unique_ptr<Cholmod> llt_;
#endif
  double factorBytes_ = std::numeric_limits<double>::quiet_NaN(), flops_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt_;
  bool ldltAnalyzed_ = false, lastLlt_ = false, usedLdlt_ = false, useLdlt_ = false, shifted_ = false;
  bool simplicial_ = false;
  int shifts_ = 0;
  int threads_ = 0, usedThreads_ = 0;
  bool outOfMemory_ = false;
};

// Memory this process may still take, bytes: MemAvailable of /proc/meminfo, capped by the
// cgroup's limit (NaN where neither is readable).
double availableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  double available = std::numeric_limits<double>::quiet_NaN();
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") {
      available = kb * 1024.0;
      break;
    }
  // A container's cgroup (v2) limit can be far below the host's free memory.
  std::ifstream maxIn("/sys/fs/cgroup/memory.max"), curIn("/sys/fs/cgroup/memory.current");
  double limit = 0, current = 0;
  if (maxIn >> limit && curIn >> current && limit > current)  // "max" (no limit) fails to parse
    available = std::isnan(available) ? limit - current : std::min(available, limit - current);
  return available;
}

struct Timers {
  double assemble = 0, factorize = 0, solve = 0, force = 0;
};

// Eigen's CG preconditioner interface over a factorisation made elsewhere (of P, not of the
// matrix CG iterates with).
struct FactorPreconditioner {
  const SparseSolver* factor = nullptr;
  FactorPreconditioner() = default;
  template <typename M>
  explicit FactorPreconditioner(const M&) {}
  template <typename M>
  FactorPreconditioner& analyzePattern(const M&) { return *this; }
  template <typename M>
  FactorPreconditioner& factorize(const M&) { return *this; }
  template <typename M>
  FactorPreconditioner& compute(const M&) { return *this; }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return factor->solve(b); }
  Eigen::ComputationInfo info() const { return Eigen::Success; }
};
}  // namespace

bool parseNewtonLinearSolver(const std::string& name, NewtonLinearSolver& out) {
  if (name == "auto") out = NewtonLinearSolver::Auto;
  else if (name == "direct") out = NewtonLinearSolver::Direct;
  else if (name == "iterative") out = NewtonLinearSolver::Iterative;
  else return false;
  return true;
}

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
  SparseSolver direct(opt.factorThreads), precond(opt.factorThreads);
  ForceWorkspace ws = model.makeWorkspace();
  Eigen::Matrix3Xd f(3, N), fp(3, N), fm(3, N);
  Timers tm;
  const double extent = (model.referencePositions().rowwise().maxCoeff() - model.referencePositions().rowwise().minCoeff()).maxCoeff();
  // Absolute force floor: the nodal force of a 1e-6 strain on a typical element, so that a
  // problem with no load at all is recognised as converged.
  double modulus = 0;
  for (const auto& r : model.regions()) modulus = std::max(modulus, smallStrainModuli(r.material).pWave());
  const double hTypical = std::cbrt(model.elementVolume(model.elementCount() / 2));
  const double forceFloor = 1e-6 * modulus * hTypical * hTypical;
  // A factor that does not fit would end in the kernel's OOM killer (or swap for hours):
  // refuse before factorising, from CHOLMOD's symbolic prediction.
  const double limit = opt.maxFactorBytes > 0 ? opt.maxFactorBytes : 0.75 * availableMemoryBytes();
  // Auto: CG only where P ≠ K, and only with CHOLMOD (without it P's factor would be
  // SimplicialLDLᵀ, which accepts an indefinite P, and has no size prediction).
#ifdef BRAINSHIFT_HAVE_CHOLMOD
  constexpr bool haveCholmod = true;
#else
  constexpr bool haveCholmod = false;
#endif
  const bool iterative = opt.linearSolver == NewtonLinearSolver::Iterative ||
                         (opt.linearSolver == NewtonLinearSolver::Auto && haveCholmod &&
                          model.formulation() == TetFormulation::NodalAveragedPressure);
  std::unique_ptr<TangentStiffness> Tp;  // iterative: the preconditioner's one-ring tangent P
  if (iterative) Tp = std::make_unique<TangentStiffness>(model, dofs, TangentStiffness::SlotCoupling::ElementLumped);
  SparseSolver& solver = iterative ? precond : direct;  // the factorisation in use (of K, or of P)
  {
    const double need = iterative ? precond.analyze(Tp->matrix()) : direct.analyze(T.matrix());
    if (need > limit) {  // false when either is NaN (no prediction, or no /proc/meminfo)
      rep.status = SolveStatus::OutOfMemory;
      rep.timings.push_back({"setup", since(tStart)});
      std::ostringstream os;
      os << "Newton: OutOfMemory: the Cholesky factor of the " << nf << "-DOF "
         << (iterative ? "one-ring preconditioner" : "tangent") << " would take " << need / 1e9
         << " GB (CHOLMOD's symbolic analysis; " << solver.flops() / 1e12 << " TFlop per factorisation), above the "
         << limit / 1e9 << " GB allowed ("
         << (opt.maxFactorBytes > 0 ? "as set" : "3/4 of the available memory")
         << "; NewtonOptions::maxFactorBytes, scene solver.max_factor_gb); nothing was factorised. "
         << (iterative || model.formulation() != TetFormulation::NodalAveragedPressure
                 ? ""
                 : "The iterative linear solver needs a smaller factor (NewtonLinearSolver::Iterative / Auto, scene "
                   "solver.linear_solver). ")
         << "Use dynamic relaxation, or a coarser mesh";
      rep.message = os.str();
      if (opt.verbose) std::fprintf(stderr, "%s\n", rep.message.c_str());
      return rep;  // u = 0: finite
    }
  }
  rep.timings.push_back({"setup", since(tStart)});

  // --- frictionless contact: penalty + augmented Lagrangian multipliers -------------
  // The active set is frozen within Newton iterations (the inner problem is smooth, so
  // Newton converges quadratically instead of chattering as nodes enter and leave it) and
  // re-detected between them, together with the multiplier updates.
  const ContactConstraint& contact = opt.contact;
  const int nc = contact.surface ? static_cast<int>(contact.nodes.size()) : 0;
  if (!contact.levels.empty() && contact.levels.size() != contact.nodes.size())
    throw std::invalid_argument("solveNewton: contact.levels must be empty or hold one level per contact node");
  std::vector<double> mult(static_cast<std::size_t>(nc), 0.0);  // λ_i, µN
  std::vector<char> active(static_cast<std::size_t>(nc), 0);
  const double kPenalty = opt.contactPenalty * modulus * hTypical;  // µN/mm
  const Eigen::Matrix3Xd& X0 = model.referencePositions();
  // Residual floor of the penalty forces: k g_i is computed from positions of size |x|
  // (LPS coordinates, often ~100 mm), so it carries a round-off of ~k ε |x| — above
  // residualTolerance × (loads, reactions) once k is large, and no iteration can go below it.
  // (Its displacement equivalent, ε |x|, is far below displacementTolerance.)
  const double contactRoundoff =
      nc > 0 ? 16 * std::numeric_limits<double>::epsilon() * kPenalty * (X0.cwiseAbs().maxCoeff() + extent) : 0.0;
  auto query = [&](int k, const Eigen::Matrix3Xd& x) {
    const int i = contact.nodes[k];
    return contactQuery(contact, k, X0.col(i) + x.col(i));
  };
  // Nodes that touch the surface at the start (the skull: every one, each at its own
  // level) are active from it: they are in contact, and the first solve needs them (left
  // inactive, ~1/3 of them are pushed through and join only after it).
  for (int k = 0; k < nc; ++k) active[k] = query(k, u).signedDistance >= -opt.contactTolerance;
  // Normal force λ_i + k g_i of an active node (negative while it pulls on the surface).
  auto contactPressure = [&](int k, const SurfaceQuery& q) { return mult[k] + kPenalty * q.signedDistance; };
  auto force = [&](const Eigen::Matrix3Xd& x, Eigen::Matrix3Xd& out) {
    const auto t0 = Clock::now();
    const ForceCheck c = model.internalForce(x, out, ws);
    for (int k = 0; k < nc; ++k) {
      if (!active[k]) continue;
      const SurfaceQuery q = query(k, x);
      out.col(contact.nodes[k]) += contactPressure(k, q) * q.normal;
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
  // Second-order correction of a Newton step on the active contact nodes: x = u + s δu
  // moves node i along the tangent plane at u, which on a curved surface changes its gap by
  // O(|δu|²) (Δs²/2R on a radius R) beyond the linear prediction g(u) + s n·δu_i; put the
  // node back to its predicted gap along the normal. With the penalty k that curvature
  // error would cost k Δs²/2R of force; with the correction Newton keeps its quadratic
  // convergence while nodes slide over curved parts of the surface. (No-op on flat parts.)
  auto followSurface = [&](Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& from) {
    for (int k = 0; k < nc; ++k) {
      if (!active[k]) continue;
      const int i = contact.nodes[k];
      const SurfaceQuery q0 = query(k, from);
      const SurfaceQuery q = query(k, x);
      const double predicted = q0.signedDistance + q0.normal.dot(x.col(i) - from.col(i));
      // along the distance gradient (x − c)/g where the closest point c is well defined (at
      // an edge or vertex of a faceted surface it differs from the pseudo-normal), so that g
      // changes by exactly the correction
      const Eigen::Vector3d d = X0.col(i) + x.col(i) - q.closest;
      const Eigen::Vector3d n = d.norm() > 1e-6 * hTypical ? Eigen::Vector3d(d / q.signedDistance) : q.normal;
      x.col(i) -= (q.signedDistance - predicted) * n;
    }
  };
  auto energy = [&](double lam, const Eigen::Matrix3Xd& x) {
    double e = model.strainEnergy(x) - lam * (dofs.load.array() * x.array()).sum();
    for (int k = 0; k < nc; ++k) {
      if (!active[k]) continue;
      const double g = query(k, x).signedDistance;
      e += mult[k] * g + 0.5 * kPenalty * g * g;  // ∫ (λ + k g) dg: the force above is its gradient
    }
    return e;
  };
  double lam = 0, dlam = 1.0 / std::max(1, opt.initialLoadSteps);
  Eigen::SparseMatrix<double> Kc, Pc;  // K and P with the contact blocks (lower triangles)
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower, FactorPreconditioner> cg;
  cg.preconditioner().factor = &precond;
  cg.setMaxIterations(std::max(1, opt.maxCgIterations));
  long cgIterations = 0;
  int cgSolves = 0, cgUnconverged = 0, cgMost = 0, cgUphill = 0;
  bool precondCurrent = false;  // P factorised in this load step attempt (reusePreconditioner)
  auto factorAt = [&](const Eigen::Matrix3Xd& x) {
    auto t0 = Clock::now();
    T.assemble(x);
    // contact: the Hessian of λ g + k g²/2 on the free DOFs of active nodes,
    //   k ∇g ∇gᵀ + (λ + k g) ∇²g,
    // the second term (the surface's curvature, e.g. −(λ + k g)/R tangentially on a convex
    // obstacle of radius R) from RigidSurface::gapHessian (exact for a smoothed surface; for
    // a faceted one, central differences of its normal). Without it Newton converges only
    // linearly while a loaded node slides over a curved surface. Lower triangle; the node's
    // 3×3 block is in the pattern.
    const bool refreshP = Tp && !(opt.reusePreconditioner && nc == 0 && precondCurrent);
    if (refreshP) Tp->assemble(x);
    if (nc > 0) {
      Kc = T.matrix();
      if (refreshP) Pc = Tp->matrix();
      const double delta = 1e-2 * hTypical;  // mm: smooths the jumps of a faceted surface's normal
      for (int k = 0; k < nc; ++k) {
        if (!active[k]) continue;
        const int i = contact.nodes[k];
        const Eigen::Vector3d xi = X0.col(i) + x.col(i);
        const double level = contact.levels.empty() ? 0.0 : contact.levels[static_cast<std::size_t>(k)];
        const SurfaceQuery q = contact.surface->queryLevel(xi, level);
        const Eigen::Matrix3d kn = kPenalty * q.normal * q.normal.transpose();
        const Eigen::Matrix3d curvature = contactPressure(k, q) * contact.surface->gapHessian(xi, level, delta);
        const Eigen::Matrix3d Kn = kn + curvature;
        // P gets the curvature term's positive part only: where the surface bulges into the
        // body (p ∇²g with negative eigenvalues, ~p/s at a rounded kink) it can make K
        // indefinite, and P must stay SPD. K keeps it: CG answers K's system.
        Eigen::Matrix3d Pn = Kn;
        if (refreshP && Tp) {
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
          es.computeDirect(curvature);
          Pn = kn + es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() * es.eigenvectors().transpose();
        }
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) {
            const int fa = freeOf[3 * i + a], fb = freeOf[3 * i + b];
            if (fa < 0 || fb < 0 || fa < fb) continue;
            Kc.coeffRef(fa, fb) += Kn(a, b);
            if (refreshP) Pc.coeffRef(fa, fb) += Pn(a, b);
          }
      }
    }
    tm.assemble += since(t0);
    t0 = Clock::now();
    // Away from a stable equilibrium K can be indefinite: first cut the load step; accept
    // an indefinite factorisation only once the increment is already small.
    // The preconditioner is only ever Cholesky (possibly shifted): CG needs it SPD.
    bool ok = true;
    if (!Tp) ok = direct.factorize(nc > 0 ? Kc : T.matrix(), dlam <= 1.0 / 32);
    else if (refreshP) ok = precondCurrent = precond.factorize(nc > 0 ? Pc : Tp->matrix(), false);
    if (ok && Tp) cg.compute(nc > 0 ? Kc : T.matrix());  // keeps a reference: Kc lives outside
    tm.factorize += since(t0);
    if (!ok && opt.verbose)
      std::fprintf(stderr, "Newton: %s not positive definite (load increment %.4g)\n", Tp ? "preconditioner P" : "tangent", dlam);
    return ok;
  };
  // CG's relative tolerance for one correction (Iterative; Eisenstat–Walker, choice 2 with
  // γ = 0.1, α = 2, when adaptiveCgTolerance): η = 0.1 (|r_k|/|r_{k−1}|)², kept within
  // [cgTolerance, 1e-2]; the predictor and the first correction of an attempt get 1e-2.
  // Early corrections then cost few CG iterations (4 mm phantom: 367 against 1 140 CG
  // iterations at a fixed 1e-10, both in 8 Newton iterations).
  double lastRNorm = -1;  // |r| of the previous correction of this attempt (−1: none)
  auto forcing = [&](double rNorm) {
    if (!opt.adaptiveCgTolerance) return opt.cgTolerance;
    const double eta = lastRNorm > 0 ? 0.1 * std::pow(rNorm / lastRNorm, 2) : 1e-2;
    lastRNorm = rNorm;
    return std::clamp(eta, opt.cgTolerance, 1e-2);
  };
  auto solveK = [&](const Eigen::VectorXd& b) {
    const auto t0 = Clock::now();
    Eigen::VectorXd x;
    if (Tp) {
      cg.setTolerance(forcing(b.norm()));
      // An unconverged CG iterate is still used as the correction; the line search judges it.
      x = cg.solve(b);
      // CG does not check pᵀKp > 0: on an indefinite K its iterate can point uphill. Then
      // take the preconditioned residual P⁻¹b instead (a descent direction, P being SPD).
      if (b.squaredNorm() > 0 && !(b.dot(x) > 0)) {
        x = precond.solve(b);
        ++cgUphill;
      }
      ++cgSolves;
      cgIterations += cg.iterations();
      cgMost = std::max(cgMost, static_cast<int>(cg.iterations()));
      if (cg.info() != Eigen::Success) ++cgUnconverged;
      if (opt.verbose)
        std::fprintf(stderr, "Newton: CG %ld iterations, relative residual %.2e\n", static_cast<long>(cg.iterations()),
                     cg.error());
    } else {
      x = direct.solve(b);
    }
    tm.solve += since(t0);
    return x;
  };
  int contactUpdates = 0, activeNodes = 0;
  double penetration = 0;
  // After a converged Newton solve (the active set frozen): a node that penetrates more
  // than the tolerance joins the active set; an active node whose force λ + k g would pull
  // on the surface leaves it (λ = 0). The step is accepted (true) when the set is unchanged
  // and max g ≤ contactTolerance; otherwise λ_i ← λ_i + k g_i on the active nodes and Newton
  // iterates again.
  auto contactAccepted = [&](const Eigen::Matrix3Xd& x) {
    penetration = 0;
    double separation = 0;  // largest gap of an active node: pushed by λ + k g > 0 while off the surface
    bool changed = false;
    std::vector<double> p(static_cast<std::size_t>(nc), 0.0);
    for (int k = 0; k < nc; ++k) {
      const SurfaceQuery q = query(k, x);
      penetration = std::max(penetration, q.signedDistance);
      if (active[k]) {
        separation = std::max(separation, -q.signedDistance);
        p[k] = contactPressure(k, q);
        if (p[k] < 0) {
          active[k] = 0;
          p[k] = 0;
          changed = true;
        }
      } else if (q.signedDistance > opt.contactTolerance) {
        active[k] = 1;
        p[k] = contactPressure(k, q);
        changed = true;
      }
    }
    activeNodes = static_cast<int>(std::count(active.begin(), active.end(), 1));
    if (!changed && penetration <= opt.contactTolerance && separation <= opt.contactTolerance) return true;
    if (changed) precondCurrent = false;  // P's penalty blocks k n nᵀ follow the active set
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
    const std::vector<char> activeStart = active;
    bool ok = true, converged = false;
    const char* why = "tangent not positive definite or element inverted at the start";  // verbose: why an attempt failed
    inverted = -1;  // an element that inverted in a trial state of this attempt
    solver.preferCholesky();
    precondCurrent = false;
    lastRNorm = -1;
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
      lastRNorm = -1;  // the predictor's right-hand side is not a Newton residual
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
          why = "the predictor inverts an element";
          inverted = chk.invertedElement;
        }
      }
      // Nodes the predictor moved through the surface are put back onto it (their closest
      // point) and are active from the first iteration: Newton then starts near the
      // constraint instead of from penalty forces k g far beyond the loads. A predictor that
      // carried a node deeper than half an element into the surface (g_i + n_i·Δx_i with g_i,
      // n_i at the start of the step) cuts the step instead: the closest point may then lie
      // on the far side of a thin obstacle. (Sliding along the surface is not limited.)
      bool projected = false;
      for (int k = 0; ok && k < nc; ++k) {
        const int i = contact.nodes[k];
        const SurfaceQuery q = query(k, u);
        if (q.signedDistance <= opt.contactTolerance) continue;
        const SurfaceQuery q0 = query(k, uStart);
        ok = q0.normal.dot(u.col(i) - uStart.col(i)) + q0.signedDistance <= 0.5 * hTypical;
        if (!ok) why = "the predictor carries a contact node half an element deep";
        u.col(i) = q.closest - X0.col(i);
        if (!active[k]) precondCurrent = false;  // P was factored without this node's penalty block
        active[k] = 1;
        projected = true;
      }
      if (ok && projected) {
        chk = force(u, f);
        if (chk.invertedElement >= 0 || !f.allFinite()) {
          ok = false;
          why = "projecting contact nodes inverts an element";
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
        if (lastR <= std::max(opt.residualTolerance * scale, contactRoundoff) && (it > 0 || lastR <= 1e-13 * scale) &&
            (lastDu <= opt.displacementTolerance || lastR <= 1e-13 * scale)) {
          converged = true;
          break;
        }
        // Give up early on an attempt that does not converge (cheaper than a full budget).
        if (firstR < 0) firstR = lastR;
        if ((it >= 4 && lastR > firstR) || cuts >= 3) {
          ok = false;
          why = cuts >= 3 ? "three line-search cuts below 1/4 in a row" : "residual above the first after 4 iterations";
          break;
        }
        if (!factorAt(u)) {
          ok = false;
          why = "tangent not positive definite";
          break;
        }
        const Eigen::VectorXd du = solveK(r);
        ++it;
        // line search: full step if it reduces the residual; else Armijo on the energy
        const double slope = -r.dot(du);
        Eigen::Matrix3Xd trial = u;
        addFree(trial, du, 1.0);
        followSurface(trial, u);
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
              followSurface(trial, u);
              chk = force(trial, f);
            }
            if (chk.invertedElement >= 0) inverted = chk.invertedElement;
            if (chk.invertedElement >= 0 || !f.allFinite()) continue;
            accepted = slope < 0 ? energy(target, trial) <= phi0 + 1e-4 * s * slope : true;
          }
        }
        if (!accepted) {
          ok = false;
          why = "line search found no descent";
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
      if (opt.verbose)
        std::fprintf(stderr, "Newton λ=%.4f contact update %d: %d of %d nodes active, max penetration %.3e mm\n", target,
                     aug + 1, activeNodes, nc, penetration);
      if (aug + 1 >= opt.maxContactUpdates) {
        converged = false;
        why = "contact multipliers not settled within maxContactUpdates";
        break;
      }
      converged = false;  // iterate again with the updated multipliers
      force(u, f);        // f includes the contact forces of the new multipliers
      iterations += it;
      it = 0;
      firstR = -1;
      lastRNorm = -1;
      cuts = 0;
      lastDu = 1e300;
    }
    iterations += it;
    if (converged) {
      lam = target;
      ++steps;
      if (it <= 4) dlam = std::min(1.0, dlam * 2);
    } else {
      if (opt.verbose)
        std::fprintf(stderr, "Newton λ=%.4f attempt failed after %d iterations (%s): Δλ %.4g → %.4g\n", target, it,
                     ok && it >= opt.maxIterationsPerStep ? "iteration budget spent" : why, dlam, 0.5 * dlam);
      u = uStart;
      mult = multStart;
      active = activeStart;
      if (solver.outOfMemory()) {  // CHOLMOD could not allocate: smaller load steps would not help
        status = SolveStatus::OutOfMemory;
        break;
      }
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
  const double factorBytes = solver.factorBytes();
  if (std::isfinite(factorBytes))
    os << ", factor " << factorBytes / 1e9 << " GB and " << solver.flops() / 1e12 << " TFlop (symbolic analysis)";
  if (solver.factorThreads() > 0) os << ", factorised on " << solver.factorThreads() << " thread(s)";
  if (Tp)
    os << "; conjugate gradients on K preconditioned by that factor of its one-ring approximation: " << cgIterations
       << " iterations over " << cgSolves << " solves (at most " << cgMost << "), " << cgUnconverged
       << " stopped at maxCgIterations, " << cgUphill << " replaced by P⁻¹r (not a descent direction)";
  if (nc > 0)
    os << "; contact: " << activeNodes << " of " << nc << " nodes active, max penetration " << penetration << " mm after "
       << contactUpdates << " multiplier updates";
  rep.message = os.str();
  if (opt.verbose) std::fprintf(stderr, "%s\n", rep.message.c_str());
  return rep;
}

}  // namespace brainshift
