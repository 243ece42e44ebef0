#include "fem/newton_linear_system.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/stopwatch.h"

namespace brainshift {

namespace {
#ifdef BRAINSHIFT_HAVE_CHOLMOD
constexpr bool kHaveCholmod = true;
#else
constexpr bool kHaveCholmod = false;
#endif
}  // namespace

NewtonLinearSystem::NewtonLinearSystem(const FeModel& model, const DofConstraints& dofs, const NewtonOptions& options)
    : opt_(options), K_(model, dofs), direct_(options.factorThreads), precond_(options.factorThreads) {
  // Auto: CG only where P ≠ K, and only with CHOLMOD (without it P's factor would be
  // SimplicialLDLᵀ, which accepts an indefinite P, and has no size prediction).
  const bool iterative = options.linearSolver == NewtonLinearSolver::Iterative ||
                         (options.linearSolver == NewtonLinearSolver::Auto && kHaveCholmod &&
                          model.formulation() == TetFormulation::NodalAveragedPressure);
  if (iterative)
    P_ = std::make_unique<TangentStiffness>(model, dofs, TangentStiffness::SlotCoupling::ElementLumped);
  cg_.preconditioner().factor = &precond_;
  cg_.setMaxIterations(std::max(1, options.maxCgIterations));
}

double NewtonLinearSystem::predictFactorBytes() {
  return iterative() ? precond_.analyze(P_->matrix()) : direct_.analyze(K_.matrix());
}

void NewtonLinearSystem::startAttempt() {
  (iterative() ? precond_ : direct_).preferCholesky();
  precondCurrent_ = false;
  lastRNorm_ = -1;
}

bool NewtonLinearSystem::factorAt(const Eigen::Matrix3Xd& x, const AugmentedLagrangianContact& contact, double dlam) {
  auto t0 = Clock::now();
  K_.assemble(x);
  // With contact P is refactored at every iteration: its penalty blocks k n nᵀ, far stiffer
  // than an element, follow the nodes' normals.
  const bool withContact = contact.size() > 0;
  const bool refreshP = P_ && !(opt_.reusePreconditioner && !withContact && precondCurrent_);
  if (refreshP) P_->assemble(x);
  if (withContact) {
    Kc_ = K_.matrix();
    if (refreshP) Pc_ = P_->matrix();
    contact.addHessian(x, K_.freeIndex(), Kc_, refreshP ? &Pc_ : nullptr);
  }
  tAssemble_ += secondsSince(t0);
  t0 = Clock::now();
  // Away from a stable equilibrium K can be indefinite: the caller first cuts the load step;
  // an indefinite factorisation is accepted only once the increment is already small.
  bool ok = true;
  if (!P_) ok = direct_.factorize(withContact ? Kc_ : K_.matrix(), dlam <= 1.0 / 32);
  else if (refreshP) ok = precondCurrent_ = precond_.factorize(withContact ? Pc_ : P_->matrix(), false);
  if (ok && P_) cg_.compute(withContact ? Kc_ : K_.matrix());  // keeps a reference to the matrix
  tFactorize_ += secondsSince(t0);
  if (!ok && opt_.verbose)
    std::fprintf(stderr, "Newton: %s not positive definite (load increment %.4g)\n", P_ ? "preconditioner P" : "tangent",
                 dlam);
  return ok;
}

// CG's relative tolerance for one correction (adaptiveCgTolerance: Eisenstat–Walker, choice 2
// with γ = 0.1, α = 2): η = 0.1 (|r_k|/|r_{k−1}|)², kept within [cgTolerance, 1e-2]; the
// first correction of a sequence gets 1e-2. Early corrections then cost few CG iterations.
double NewtonLinearSystem::forcing(double rNorm) {
  if (!opt_.adaptiveCgTolerance) return opt_.cgTolerance;
  const double eta = lastRNorm_ > 0 ? 0.1 * std::pow(rNorm / lastRNorm_, 2) : 1e-2;
  lastRNorm_ = rNorm;
  return std::clamp(eta, opt_.cgTolerance, 1e-2);
}

Eigen::VectorXd NewtonLinearSystem::solve(const Eigen::VectorXd& b) {
  const auto t0 = Clock::now();
  Eigen::VectorXd x;
  if (P_) {
    cg_.setTolerance(forcing(b.norm()));
    // An unconverged CG iterate is still used as the correction; the line search judges it.
    x = cg_.solve(b);
    // CG does not check pᵀKp > 0: on an indefinite K its iterate can point uphill. Then take
    // the preconditioned residual P⁻¹b instead (a descent direction, P being SPD).
    if (b.squaredNorm() > 0 && !(b.dot(x) > 0)) {
      x = precond_.solve(b);
      ++cgUphill_;
    }
    ++cgSolves_;
    cgIterations_ += cg_.iterations();
    cgMost_ = std::max(cgMost_, static_cast<int>(cg_.iterations()));
    if (cg_.info() != Eigen::Success) ++cgUnconverged_;
    if (opt_.verbose)
      std::fprintf(stderr, "Newton: CG %ld iterations, relative residual %.2e\n", static_cast<long>(cg_.iterations()),
                   cg_.error());
  } else {
    x = direct_.solve(b);
  }
  tSolve_ += secondsSince(t0);
  return x;
}

void NewtonLinearSystem::describe(std::ostream& os) const {
  const SparseCholesky& f = factor();
  os << f.name();
  if (f.shifts()) os << " (" << f.shifts() << " shifted factorisations)";
  const double factorBytes = f.factorBytes();
  if (std::isfinite(factorBytes))
    os << ", factor " << factorBytes / 1e9 << " GB and " << f.flops() / 1e12 << " TFlop (symbolic analysis)";
  if (f.factorThreads() > 0) os << ", factorised on " << f.factorThreads() << " thread(s)";
  if (P_)
    os << "; conjugate gradients on K preconditioned by that factor of its one-ring approximation: " << cgIterations_
       << " iterations over " << cgSolves_ << " solves (at most " << cgMost_ << "), " << cgUnconverged_
       << " stopped at maxCgIterations, " << cgUphill_ << " replaced by P⁻¹r (not a descent direction)";
}

}  // namespace brainshift
