#include "fem/newton_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "core/available_memory.h"
#include "core/stopwatch.h"
#include "fem/augmented_lagrangian_contact.h"
#include "fem/newton_linear_system.h"

namespace brainshift {

bool parseNewtonLinearSolver(const std::string& name, NewtonLinearSolver& out) {
  if (name == "auto") out = NewtonLinearSolver::Auto;
  else if (name == "direct") out = NewtonLinearSolver::Direct;
  else if (name == "iterative") out = NewtonLinearSolver::Iterative;
  else return false;
  return true;
}

namespace {

// One Newton solve: the model, its constraints and the state that load steps share. run()
// is the load-step loop; a load-step attempt is predict() then iterate(), accepted or cut back.
class NewtonSolve {
 public:
  NewtonSolve(const FeModel& model, const DofConstraints& dofs, const NewtonOptions& opt, Eigen::Matrix3Xd& u)
      : model_(model),
        dofs_(dofs),
        opt_(opt),
        u_(u),
        N_(model.nodeCount()),
        system_(model, dofs, opt),
        ws_(model.makeWorkspace()),
        f_(3, N_),
        fp_(3, N_),
        fm_(3, N_) {
    const Eigen::Matrix3Xd& X0 = model.referencePositions();
    extent_ = (X0.rowwise().maxCoeff() - X0.rowwise().minCoeff()).maxCoeff();
    // Absolute force floor: the nodal force of a 1e-6 strain on a typical element, so that a
    // problem with no load at all is recognised as converged.
    for (const auto& r : model.regions()) modulus_ = std::max(modulus_, smallStrainModuli(r.material).pWave());
    hTypical_ = std::cbrt(model.elementVolume(model.elementCount() / 2));
    forceFloor_ = 1e-6 * modulus_ * hTypical_ * hTypical_;
  }

  /// A factor that does not fit would end in the kernel's OOM killer (or swap for hours):
  /// refused before factorising, from CHOLMOD's symbolic prediction. The message, or nothing.
  std::optional<std::string> refuseOversizedFactor();
  /// The load-step loop from λ = 0 to 1; fills the report's status and counts.
  void run(SolveReport& rep);

 private:
  // State of one load-step attempt λ → target.
  struct Attempt {
    double target = 0;
    bool ok = true, converged = false;
    const char* why = "tangent not positive definite or element inverted at the start";  // verbose: why it failed
    int inverted = -1;  // an element that inverted in a trial state of this attempt
    int it = 0;         // Newton iterations since the last multiplier update
    double firstR = -1; // residual at the first iteration (since the last multiplier update)
    int cuts = 0;       // consecutive line-search cuts below s = 1/4
  };
  void predict(Attempt& a, const Eigen::Matrix3Xd& uStart);
  void iterate(Attempt& a);
  bool newtonStep(Attempt& a);

  ForceCheck force(const Eigen::Matrix3Xd& x, Eigen::Matrix3Xd& out);
  Eigen::VectorXd residual(double lam, const Eigen::Matrix3Xd& fint) const;
  void addFree(Eigen::Matrix3Xd& x, const Eigen::VectorXd& d, double s) const;
  double energy(double lam, const Eigen::Matrix3Xd& x) const;
  void finish(SolveReport& rep);

  const FeModel& model_;
  const DofConstraints& dofs_;
  const NewtonOptions& opt_;
  Eigen::Matrix3Xd& u_;
  const int N_;
  NewtonLinearSystem system_;
  std::unique_ptr<AugmentedLagrangianContact> contact_;  // made in run(), after the memory check
  ForceWorkspace ws_;
  Eigen::Matrix3Xd f_, fp_, fm_;  // f_int (+ contact) at u_, and at u_ ± h δu_c
  double extent_ = 0, modulus_ = 0, hTypical_ = 0, forceFloor_ = 0;
  double contactRoundoff_ = 0;
  double tForce_ = 0;
  double lam_ = 0, dlam_ = 1;
  int iterations_ = 0, steps_ = 0;
  double lastDu_ = 0, lastR_ = 0;
  SolveStatus status_ = SolveStatus::Converged;
  int inverted_ = -1;
};

std::optional<std::string> NewtonSolve::refuseOversizedFactor() {
  const double limit = opt_.maxFactorBytes > 0 ? opt_.maxFactorBytes : 0.75 * availableMemoryBytes();
  const double need = system_.predictFactorBytes();
  if (!(need > limit)) return std::nullopt;  // also when either is NaN (no prediction, or no /proc/meminfo)
  const bool iterative = system_.iterative();
  std::ostringstream os;
  os << "Newton: OutOfMemory: the Cholesky factor of the " << system_.freeCount() << "-DOF "
     << (iterative ? "one-ring preconditioner" : "tangent") << " would take " << need / 1e9
     << " GB (CHOLMOD's symbolic analysis; " << system_.factor().flops() / 1e12
     << " TFlop per factorisation), above the " << limit / 1e9 << " GB allowed ("
     << (opt_.maxFactorBytes > 0 ? "as set" : "3/4 of the available memory")
     << "; NewtonOptions::maxFactorBytes, scene solver.max_factor_gb); nothing was factorised. "
     << (iterative || model_.formulation() != TetFormulation::NodalAveragedPressure
             ? ""
             : "The iterative linear solver needs a smaller factor (NewtonLinearSolver::Iterative / Auto, scene "
               "solver.linear_solver). ")
     << "Use dynamic relaxation, or a coarser mesh";
  return os.str();
}

// f_int(x) plus the active contact forces.
ForceCheck NewtonSolve::force(const Eigen::Matrix3Xd& x, Eigen::Matrix3Xd& out) {
  const auto t0 = Clock::now();
  const ForceCheck c = model_.internalForce(x, out, ws_);
  contact_->addForces(x, out);
  tForce_ += secondsSince(t0);
  return c;
}

// Free part of (λ f_ext − f_int).
Eigen::VectorXd NewtonSolve::residual(double lam, const Eigen::Matrix3Xd& fint) const {
  const std::vector<int>& freeOf = system_.freeIndex();
  Eigen::VectorXd r(system_.freeCount());
  for (int i = 0; i < 3 * N_; ++i)
    if (freeOf[i] >= 0) r[freeOf[i]] = lam * dofs_.load.data()[i] - fint.data()[i];
  return r;
}

void NewtonSolve::addFree(Eigen::Matrix3Xd& x, const Eigen::VectorXd& d, double s) const {
  const std::vector<int>& freeOf = system_.freeIndex();
  for (int i = 0; i < 3 * N_; ++i)
    if (freeOf[i] >= 0) x.data()[i] += s * d[freeOf[i]];
}

// Total potential: strain energy − λ f_ext·x + the contact potential.
double NewtonSolve::energy(double lam, const Eigen::Matrix3Xd& x) const {
  double e = model_.strainEnergy(x) - lam * (dofs_.load.array() * x.array()).sum();
  contact_->addEnergy(x, e);
  return e;
}

// Tangent predictor: constrained DOFs move to their values at the target, free DOFs by
//   K_ff δu_f = r_f − K_fc δu_c,
// backed off by halving if it inverts an element; contact nodes it carries through the
// surface are put back onto it.
void NewtonSolve::predict(Attempt& a, const Eigen::Matrix3Xd& uStart) {
  Eigen::Matrix3Xd dc = Eigen::Matrix3Xd::Zero(3, N_);
  for (int i : dofs_.constrainedDofs) dc.data()[i] = (a.target - lam_) * dofs_.value.data()[i];
  ForceCheck chk = force(u_, f_);
  a.ok = chk.invertedElement < 0 && system_.factorAt(u_, *contact_, dlam_);
  if (!a.ok) {
    if (chk.invertedElement >= 0) a.inverted = chk.invertedElement;
    return;
  }
  Eigen::VectorXd rhs = residual(a.target, f_);
  const double dcMax = dc.cwiseAbs().maxCoeff();
  if (dcMax > 0) {  // K_fc δu_c by a central difference of f_int along δu_c
    const double h = 1e-7 * extent_ / dcMax;
    force(u_ + h * dc, fp_);
    force(u_ - h * dc, fm_);
    // residual(0, ·) = −f_int,f, so (f_int(u+hδc) − f_int(u−hδc))_f = residual(0, fm) − residual(0, fp)
    rhs -= (residual(0.0, fm_) - residual(0.0, fp_)) / (2 * h);
  }
  const Eigen::VectorXd du = system_.solve(rhs);
  system_.restartForcing();  // the predictor's right-hand side is not a Newton residual
  double s = 1.0;
  for (int k = 0; k <= opt_.maxLineSearchHalvings; ++k, s *= 0.5) {
    Eigen::Matrix3Xd trial = u_ + dc;
    addFree(trial, du, s);
    chk = force(trial, f_);
    if (chk.invertedElement < 0 && f_.allFinite()) {
      u_ = trial;
      lastDu_ = s * du.cwiseAbs().maxCoeff();
      break;
    }
    if (chk.invertedElement >= 0) a.inverted = chk.invertedElement;
    if (k == opt_.maxLineSearchHalvings) {
      a.ok = false;
      a.why = "the predictor inverts an element";
      a.inverted = chk.invertedElement;
    }
  }
  if (!a.ok) return;
  bool projected = false, activated = false;
  a.ok = contact_->projectPredictor(u_, uStart, projected, activated);
  if (activated) system_.invalidatePreconditioner();  // P was factored without those nodes' penalty blocks
  if (!a.ok) {
    a.why = "the predictor carries a contact node half an element deep";
    return;
  }
  if (projected) {
    chk = force(u_, f_);
    if (chk.invertedElement >= 0 || !f_.allFinite()) {
      a.ok = false;
      a.why = "projecting contact nodes inverts an element";
      a.inverted = chk.invertedElement;
    }
  }
}

// One Newton iteration at λ = target with a line search: the full step if it reduces |r|,
// else backtracking (Armijo) on the total potential. False when the attempt is over
// (converged, or failed: a.ok false).
bool NewtonSolve::newtonStep(Attempt& a) {
  const Eigen::VectorXd r = residual(a.target, f_);
  double scale = std::max(a.target * dofs_.load.cwiseAbs().maxCoeff(), f_.cwiseAbs().maxCoeff());
  scale = std::max(scale, forceFloor_);
  lastR_ = r.size() ? r.cwiseAbs().maxCoeff() : 0.0;
  if (lastR_ <= std::max(opt_.residualTolerance * scale, contactRoundoff_) && (a.it > 0 || lastR_ <= 1e-13 * scale) &&
      (lastDu_ <= opt_.displacementTolerance || lastR_ <= 1e-13 * scale)) {
    a.converged = true;
    return false;
  }
  // Give up early on an attempt that does not converge (cheaper than a full budget).
  if (a.firstR < 0) a.firstR = lastR_;
  if ((a.it >= 4 && lastR_ > a.firstR) || a.cuts >= 3) {
    a.ok = false;
    a.why = a.cuts >= 3 ? "three line-search cuts below 1/4 in a row" : "residual above the first after 4 iterations";
    return false;
  }
  if (!system_.factorAt(u_, *contact_, dlam_)) {
    a.ok = false;
    a.why = "tangent not positive definite";
    return false;
  }
  const Eigen::VectorXd du = system_.solve(r);
  ++a.it;
  const double slope = -r.dot(du);
  Eigen::Matrix3Xd trial = u_;
  addFree(trial, du, 1.0);
  contact_->followSurface(trial, u_);
  ForceCheck chk = force(trial, f_);
  if (chk.invertedElement >= 0) a.inverted = chk.invertedElement;
  bool accepted = chk.invertedElement < 0 && f_.allFinite() && residual(a.target, f_).norm() < r.norm();
  double s = 1.0;
  if (!accepted) {
    const double phi0 = energy(a.target, u_);
    for (int k = 0; k < opt_.maxLineSearchHalvings && !accepted; ++k) {
      if (k > 0) {
        s *= 0.5;
        trial = u_;
        addFree(trial, du, s);
        contact_->followSurface(trial, u_);
        chk = force(trial, f_);
      }
      if (chk.invertedElement >= 0) a.inverted = chk.invertedElement;
      if (chk.invertedElement >= 0 || !f_.allFinite()) continue;
      accepted = slope < 0 ? energy(a.target, trial) <= phi0 + 1e-4 * s * slope : true;
    }
  }
  if (!accepted) {
    a.ok = false;
    a.why = "line search found no descent";
    return false;
  }
  u_ = trial;
  lastDu_ = s * du.cwiseAbs().maxCoeff();
  a.cuts = s < 0.25 ? a.cuts + 1 : 0;
  if (opt_.verbose)
    std::fprintf(stderr, "Newton λ=%.4f it %d: |r| %.3e (scale %.3e), |du| %.3e, s %.3g\n", a.target, a.it, lastR_, scale,
                 lastDu_, s);
  return true;
}

// Newton iterations at λ = target, repeated after each contact multiplier update until the
// contact is settled.
void NewtonSolve::iterate(Attempt& a) {
  for (int aug = 0; a.ok; ++aug) {
    while (a.ok && a.it < opt_.maxIterationsPerStep && newtonStep(a)) {
    }
    if (!a.converged || contact_->size() == 0) return;
    const AugmentedLagrangianContact::Update up = contact_->updateMultipliers(u_);
    if (up.changed) system_.invalidatePreconditioner();  // P's penalty blocks k n nᵀ follow the active set
    if (up.accepted) return;
    if (opt_.verbose)
      std::fprintf(stderr, "Newton λ=%.4f contact update %d: %d of %d nodes active, max penetration %.3e mm\n", a.target,
                   aug + 1, contact_->activeCount(), contact_->size(), contact_->penetration());
    if (aug + 1 >= opt_.maxContactUpdates) {
      a.converged = false;
      a.why = "contact multipliers not settled within maxContactUpdates";
      return;
    }
    a.converged = false;  // iterate again with the updated multipliers
    force(u_, f_);        // f includes the contact forces of the new multipliers
    iterations_ += a.it;
    a.it = 0;
    a.firstR = -1;
    system_.restartForcing();
    a.cuts = 0;
    lastDu_ = 1e300;
  }
}

void NewtonSolve::run(SolveReport& rep) {
  const ContactConstraint& contact = opt_.contact;
  const double kPenalty = opt_.contactPenalty * modulus_ * hTypical_;  // µN/mm
  contact_ = std::make_unique<AugmentedLagrangianContact>(contact, model_.referencePositions(), kPenalty,
                                                          opt_.contactTolerance, hTypical_);
  // Residual floor of the penalty forces: k g_i is computed from positions of size |x| (LPS
  // coordinates, often ~100 mm), so it carries a round-off of ~k ε |x| — above
  // residualTolerance × (loads, reactions) once k is large, and no iteration can go below it.
  // (Its displacement equivalent, ε |x|, is far below displacementTolerance.)
  contactRoundoff_ = contact_->size() > 0 ? 16 * std::numeric_limits<double>::epsilon() * kPenalty *
                                                (model_.referencePositions().cwiseAbs().maxCoeff() + extent_)
                                          : 0.0;
  contact_->activateTouching(u_);
  dlam_ = 1.0 / std::max(1, opt_.initialLoadSteps);
  while (lam_ < 1.0) {
    Attempt a;
    a.target = std::min(1.0, lam_ + dlam_);
    const Eigen::Matrix3Xd uStart = u_;
    const AugmentedLagrangianContact::State contactStart = contact_->state();
    system_.startAttempt();
    predict(a, uStart);
    iterate(a);
    iterations_ += a.it;
    if (a.converged) {  // accept; grow the increment after an easy step
      lam_ = a.target;
      ++steps_;
      if (a.it <= 4) dlam_ = std::min(1.0, dlam_ * 2);
      continue;
    }
    // cut back
    if (opt_.verbose)
      std::fprintf(stderr, "Newton λ=%.4f attempt failed after %d iterations (%s): Δλ %.4g → %.4g\n", a.target, a.it,
                   a.ok && a.it >= opt_.maxIterationsPerStep ? "iteration budget spent" : a.why, dlam_, 0.5 * dlam_);
    u_ = uStart;
    contact_->restore(contactStart);
    inverted_ = a.inverted;
    if (system_.factor().outOfMemory()) {  // CHOLMOD could not allocate: smaller load steps would not help
      status_ = SolveStatus::OutOfMemory;
      break;
    }
    dlam_ *= 0.5;
    if (dlam_ < opt_.minLoadIncrement) {
      // Failing because trial states invert elements: the load drives an element to inversion.
      status_ = a.inverted >= 0 ? SolveStatus::InvertedElement
                                : (a.ok ? SolveStatus::MaxIterations : SolveStatus::Diverged);
      break;
    }
  }
  finish(rep);
}

void NewtonSolve::finish(SolveReport& rep) {
  rep.status = status_;
  rep.iterations = iterations_;
  rep.errorEstimate = lastDu_;
  const ForceCheck c = force(u_, f_);
  rep.minJ = c.minJ;
  rep.residual = maxFreeResidual(dofs_, status_ == SolveStatus::Converged ? 1.0 : lam_, f_);
  if (status_ == SolveStatus::InvertedElement && inverted_ >= 0) {
    rep.invertedElement = inverted_;
    rep.invertedPosition = model_.referenceCentroid(inverted_);
  }
  rep.timings.push_back({"assemble", system_.assembleSeconds()});
  rep.timings.push_back({"factorize", system_.factorizeSeconds()});
  rep.timings.push_back({"solve", system_.solveSeconds()});
  rep.timings.push_back({"force", tForce_});
  std::ostringstream os;
  os << "Newton: " << toString(status_) << " after " << iterations_ << " iterations in " << steps_
     << " load steps (reached load " << lam_ << "), last |du| " << lastDu_ << " mm, residual " << rep.residual
     << " uN, min J " << rep.minJ << ", ";
  system_.describe(os);
  if (contact_->size() > 0)
    os << "; contact: " << contact_->activeCount() << " of " << contact_->size() << " nodes active, max penetration "
       << contact_->penetration() << " mm after " << contact_->updates() << " multiplier updates";
  rep.message = os.str();
}

}  // namespace

SolveReport solveNewton(const FeModel& model, const BoundaryConditions& bc, Eigen::Matrix3Xd& u,
                        const NewtonOptions& opt) {
  const auto tStart = Clock::now();
  SolveReport rep;
  const DofConstraints dofs = resolveBoundaryConditions(model, bc);
  u.setZero(3, model.nodeCount());
  NewtonSolve newton(model, dofs, opt, u);
  if (const std::optional<std::string> refusal = newton.refuseOversizedFactor()) {
    rep.status = SolveStatus::OutOfMemory;
    rep.timings.push_back({"setup", secondsSince(tStart)});
    rep.message = *refusal;
    if (opt.verbose) std::fprintf(stderr, "%s\n", rep.message.c_str());
    return rep;  // u = 0: finite
  }
  rep.timings.push_back({"setup", secondsSince(tStart)});
  newton.run(rep);
  if (opt.verbose) std::fprintf(stderr, "%s\n", rep.message.c_str());
  return rep;
}

}  // namespace brainshift
