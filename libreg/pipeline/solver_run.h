#pragma once
// The one place where a job's solver choice becomes a solver call: `brainshift solve` and
// `brainshift register` both describe what they want as a SolverChoice and run it here.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fem/boundary_conditions.h"
#include "fem/contact.h"
#include "fem/explicit_dynamics.h"
#include "fem/fe_model.h"
#include "fem/newton_solver.h"
#include "fem/solve_report.h"

namespace brainshift {

/// Smallest dynamic-relaxation tolerance accepted, relative to the model's extent (the
/// diagonal of its bounding box): a bound below double round-off of the positions is never
/// reached, and the run would only exhaust its step budget.
constexpr double kMinRelativeTolerance = 1e-9;

/// Which solver a job runs.
enum class SolverKind {
  DynamicRelaxation,  ///< adaptive dynamic relaxation (solveDynamicRelaxation): static, matrix-free
  Newton,             ///< Newton–Raphson with load stepping (solveNewton): static, consistent tangent
  Explicit,           ///< explicit dynamics (solveExplicitDynamics): the transient, viscoelastic state included
};

/// The solver's name as scenes, solve.json and the CLI spell it: "dynamic-relaxation",
/// "newton", "explicit".
const char* toString(SolverKind kind);

/// Name of a tet formulation as scenes, solve.json and the CLI spell it:
/// "averaged-pressure", "linear", "quadratic", "quadratic-mean-dilatation".
const char* elementName(TetFormulation formulation);

/// The solver and the settings a job chooses. An unset setting leaves the solver's own
/// default (DynamicRelaxationOptions, NewtonOptions, ExplicitDynamicsOptions) in force, and
/// every option not listed here is always the solver's default.
struct SolverChoice {
  SolverKind kind = SolverKind::DynamicRelaxation;  ///< which solver
  /// Dynamic relaxation: bound on the displacement error, mm; at least kMinRelativeTolerance
  /// × the model's extent (runSolver throws InputError naming toleranceName below it).
  std::optional<double> toleranceMm;
  std::string toleranceName = "tolerance";  ///< how messages name toleranceMm (the caller's key or flag)
  /// Dynamic relaxation: step budget; Newton: iterations per load step; explicit: step budget.
  std::optional<int> maxIterations;
  std::optional<int> loadSteps;           ///< Newton: initial load steps
  std::optional<double> maxFactorBytes;   ///< Newton: largest predicted Cholesky factor, bytes (0 = ¾ of MemAvailable)
  std::optional<int> factorThreads;       ///< Newton: threads of the Cholesky factorisation (0 = automatic)
  std::optional<NewtonLinearSolver> linearSolver;  ///< Newton: how the corrections are solved
  /// Explicit: end time, damping, mass scaling, time histories and history sampling; its
  /// contact and verbose are replaced by runSolver's, its maxSteps by maxIterations when set.
  ExplicitDynamicsOptions explicitDynamics;
  bool verbose = false;                   ///< solver progress on stderr
  /// Dynamic relaxation only: called with the estimated fraction done (progress bars);
  /// empty = none.
  std::function<void(double fraction)> progress;
};

/// Runs the chosen solver on `model` under `bc` with `contact` (none when contact.surface is
/// null) and returns its report; `u` (mm, 3×model.nodeCount(), output) is the displacement
/// the solver returns, finite also when it failed. With the explicit solver and `history`
/// not null, `*history` receives its samples (left untouched by the static solvers).
/// Numerical failures are statuses of the report; the solvers' InputErrors propagate.
SolveReport runSolver(const SolverChoice& choice, const FeModel& model, const BoundaryConditions& bc,
                      const ContactConstraint& contact, Eigen::Matrix3Xd& u,
                      std::vector<ExplicitSample>* history = nullptr);

}  // namespace brainshift
