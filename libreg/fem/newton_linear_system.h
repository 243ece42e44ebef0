#pragma once
// The linear part of a Newton iteration: assemble the free-DOF tangent K (with the contact
// blocks), factorise it (direct) or its one-ring approximation P (preconditioned conjugate
// gradients), and solve K δu = r.
#include <Eigen/Core>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <memory>
#include <ostream>
#include <vector>

#include "fem/augmented_lagrangian_contact.h"
#include "fem/newton_solver.h"
#include "fem/sparse_cholesky.h"
#include "fem/tangent_stiffness.h"

namespace brainshift {

/// One per Newton solve. Vectors are over the free DOFs (freeIndex()); x are displacements, mm.
class NewtonLinearSystem {
 public:
  /// Decides direct or iterative from options.linearSolver (Auto: iterative for nodal-averaged
  /// pressure tets, with CHOLMOD only) and sets up the tangent(s).
  NewtonLinearSystem(const FeModel& model, const DofConstraints& dofs, const NewtonOptions& options);

  bool iterative() const { return P_ != nullptr; }
  const std::vector<int>& freeIndex() const { return K_.freeIndex(); }
  int freeCount() const { return K_.freeCount(); }
  /// The factorisation in use: of K (direct) or of P (iterative).
  const SparseCholesky& factor() const { return iterative() ? precond_ : direct_; }
  /// CHOLMOD's predicted bytes of that factor (see SparseCholesky::analyze).
  double predictFactorBytes();

  /// Start of a load-step attempt: Cholesky is tried again, P is refactored at the next
  /// factorAt, and the forcing sequence restarts.
  void startAttempt();
  /// The next solve starts a new forcing sequence (its right-hand side is not a Newton
  /// residual following the last one).
  void restartForcing() { lastRNorm_ = -1; }
  /// P must be refactored at the next factorAt (the contact's active set changed).
  void invalidatePreconditioner() { precondCurrent_ = false; }

  /// Assembles K (and P when it is refreshed) at x with the contact's Hessian blocks and
  /// factorises: direct, Cholesky of K (indefinite LDLᵀ allowed once the load increment
  /// dlam ≤ 1/32); iterative, Cholesky of P (possibly shifted, never indefinite: CG needs it
  /// SPD), refreshed at every call unless options.reusePreconditioner and no contact. False
  /// when the factorisation failed.
  bool factorAt(const Eigen::Matrix3Xd& x, const AugmentedLagrangianContact& contact, double dlam);
  /// δu with K δu = b: direct; or CG to the forcing tolerance, replaced by P⁻¹b when CG's
  /// iterate is not a descent direction (bᵀδu ≤ 0, K indefinite).
  Eigen::VectorXd solve(const Eigen::VectorXd& b);

  double assembleSeconds() const { return tAssemble_; }
  double factorizeSeconds() const { return tFactorize_; }
  double solveSeconds() const { return tSolve_; }
  /// Appends the factorisation and CG statistics to a solve's one-line summary.
  void describe(std::ostream& os) const;

 private:
  double forcing(double rNorm);

  const NewtonOptions& opt_;
  TangentStiffness K_;
  std::unique_ptr<TangentStiffness> P_;  // iterative: the preconditioner's one-ring tangent
  SparseCholesky direct_, precond_;
  Eigen::SparseMatrix<double> Kc_, Pc_;  // K and P with the contact blocks (lower triangles)
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower, FactorPreconditioner> cg_;
  bool precondCurrent_ = false;  // P factorised in this load-step attempt (reusePreconditioner)
  double lastRNorm_ = -1;        // |r| of the previous correction of this attempt (−1: none)
  long cgIterations_ = 0;
  int cgSolves_ = 0, cgUnconverged_ = 0, cgMost_ = 0, cgUphill_ = 0;
  double tAssemble_ = 0, tFactorize_ = 0, tSolve_ = 0;
};

}  // namespace brainshift
