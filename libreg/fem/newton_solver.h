#pragma once
// Newton–Raphson for the static equilibrium f_int(u) = f_ext: consistent tangent,
// adaptive load stepping, line search, sparse direct solves (CHOLMOD when available) or
// conjugate gradients preconditioned by the Cholesky of a one-ring approximation.
#include <Eigen/Core>
#include <string>

#include "fem/boundary_conditions.h"
#include "fem/contact.h"
#include "fem/fe_model.h"
#include "fem/solve_report.h"

namespace brainshift {

/// How the Newton corrections K δu = r are solved.
enum class NewtonLinearSolver {
  Auto,       ///< Iterative for nodal-averaged pressure tets (two-ring K), Direct otherwise
  Direct,     ///< Cholesky of K (CHOLMOD)
  Iterative,  ///< conjugate gradients on K, preconditioned by the Cholesky of its one-ring
              ///< approximation (TangentStiffness::SlotCoupling::ElementLumped; = K itself for
              ///< formulations without nodal averaging)
};
/// Parses "auto", "direct" or "iterative" (the scene's and the benchmarks' spelling);
/// false for any other name.
bool parseNewtonLinearSolver(const std::string& name, NewtonLinearSolver& out);

struct NewtonOptions {
  int initialLoadSteps = 1;             ///< load increments to start with (adapted: halved on failure, grown on success)
  double minLoadIncrement = 1e-4;       ///< smallest load fraction per step before giving up
  int maxIterationsPerStep = 25;        ///< Newton iterations per load step
  double displacementTolerance = 1e-8;  ///< mm: the last correction max|δu| must be below this
  double residualTolerance = 1e-9;      ///< max out-of-balance force / force scale (loads and reactions)
  int maxLineSearchHalvings = 10;       ///< backtracking steps of the line search
  bool verbose = false;                 ///< progress on stderr
  ContactConstraint contact;            ///< frictionless rigid contact (none when contact.surface is null)
  double contactPenalty = 1e3;          ///< penalty stiffness / (largest P-wave modulus × typical element size)
  double contactTolerance = 1e-6;       ///< mm: largest penetration, and largest gap of an active node, at convergence
  int maxContactUpdates = 30;           ///< augmented-Lagrangian multiplier updates per load step
  /// Bytes the Cholesky factor may take (CHOLMOD's symbolic prediction of its values, made
  /// before any factorisation: a lower bound of the memory used); above it the solve stops
  /// with OutOfMemory. 0 = ¾ of MemAvailable (capped by the cgroup limit).
  double maxFactorBytes = 0;
  /// OpenMP / BLAS threads of the Cholesky factorisation; 0 (automatic) = one thread when
  /// CHOLMOD predicts under 1e12 flops per factorisation, all threads above; above kMaxThreads
  /// (core/thread_count.h): InputError.
  int factorThreads = 0;
  NewtonLinearSolver linearSolver = NewtonLinearSolver::Auto;  ///< see NewtonLinearSolver
  double cgTolerance = 1e-10;   ///< Iterative: relative residual |r − K δu| / |r| at which CG stops (the tightest, with adaptiveCgTolerance)
  /// Iterative: loosen CG's tolerance while Newton's residual is large (Eisenstat–Walker
  /// forcing terms, between cgTolerance and 1e-2); false: cgTolerance for every correction.
  bool adaptiveCgTolerance = true;
  int maxCgIterations = 500;    ///< Iterative: CG iterations per correction (≥ 1), then its iterate is used as it is
  /// Iterative: factor P once per load step, at its start, and precondition the step's
  /// later corrections with it (false: at every iteration, as the direct solver does with K).
  /// With contact P is refactored at every iteration anyway: its penalty blocks k n nᵀ,
  /// ~1000× an element's stiffness, follow the nodes' normals.
  bool reusePreconditioner = true;
};

/// Solves for the static displacement u (mm, 3×nodeCount; output, starts from 0).
/// Each load step λ → λ + Δλ starts from a tangent predictor (constrained DOFs moved to
/// their new values, free DOFs by K_ff δu_f = r_f − K_fc δu_c), then iterates
///   K_ff(u) δu = f_ext,f(λ) − f_int,f(u),   u ← u + s δu
/// with s from a backtracking line search on the total potential energy (Armijo). A step
/// that fails (no convergence, inversion, failed factorization) is retried with half the
/// increment. K is factorised with CHOLMOD's Cholesky (supernodal for large factors,
/// simplicial for small ones), falling back to Eigen's SimplicialLDLT when K is not positive
/// definite. The returned u is always finite: the last converged load step on failure.
/// A factor predicted larger than maxFactorBytes gives OutOfMemory before any work.
///
/// The nodal-averaged pressure's tangent couples two rings of nodes, so its Cholesky factor
/// outgrows the memory at a few hundred thousand DOFs. The iterative solver factors only the
/// one-ring approximation P (each slot term g_s g_sᵀ cut to its element blocks: a several
/// times smaller factor) and runs CG on K itself, preconditioned by P⁻¹: the answer is that
/// of K, to cgTolerance. A CG result that is not a descent direction (K indefinite) is
/// replaced by P⁻¹r. Unlike the direct path there is no LDLᵀ fallback: a P that is not
/// positive definite even shifted cuts the load step.
///
/// Contact (frictionless, node on rigid surface), augmented Lagrangian: with g_i the signed
/// distance of contact node i outside the surface (or above its level,
/// ContactConstraint::levels; normal n_i = ∇g_i) and multiplier λ_i ≥ 0, an active node
/// carries p_i = λ_i + k g_i along n_i, i.e. the energy gains λ_i g_i + k g_i²/2 and K gains
/// k n_i n_iᵀ + p_i ∇²g_i (the surface curvature; P only its positive part, to stay SPD).
/// Nodes on the surface at the start are active from it. The active set is frozen during
/// Newton iterations and re-detected after they converge: nodes with g_i > contactTolerance
/// join it, nodes with p_i < 0 (pulling on the surface) leave it; then λ_i ← p_i, until the
/// set is unchanged and every active node is within contactTolerance of the surface.
/// On a faceted surface the updates can cycle where nodes meet edges: use a smoothed one
/// (SmoothedSurface).
/// Nodes the predictor pushes through the surface are put back onto it; a predictor that
/// could carry a node more than half an element deep cuts the load step (a thin obstacle
/// could be passed through).
SolveReport solveNewton(const FeModel& model, const BoundaryConditions& bc, Eigen::Matrix3Xd& u,
                        const NewtonOptions& options = {});

}  // namespace brainshift
