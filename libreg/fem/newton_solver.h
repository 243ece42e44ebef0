#pragma once
// Newton–Raphson for the static equilibrium f_int(u) = f_ext: consistent tangent,
// adaptive load stepping, line search, sparse direct solves (CHOLMOD when available).
#include <Eigen/Core>

#include "fem/boundary_conditions.h"
#include "fem/fe_model.h"
#include "fem/solve_report.h"

namespace brainshift {

struct NewtonOptions {
  int initialLoadSteps = 1;             ///< load increments to start with (adapted: halved on failure, grown on success)
  double minLoadIncrement = 1e-4;       ///< smallest load fraction per step before giving up
  int maxIterationsPerStep = 25;        ///< Newton iterations per load step
  double displacementTolerance = 1e-8;  ///< mm: the last correction max|δu| must be below this
  double residualTolerance = 1e-9;      ///< max out-of-balance force / force scale (loads and reactions)
  int maxLineSearchHalvings = 10;       ///< backtracking steps of the line search
  bool verbose = false;                 ///< progress on stderr
};

/// Solves for the static displacement u (mm, 3×nodeCount; output, starts from 0).
/// Each load step λ → λ + Δλ starts from a tangent predictor (constrained DOFs moved to
/// their new values, free DOFs by K_ff δu_f = r_f − K_fc δu_c), then iterates
///   K_ff(u) δu = f_ext,f(λ) − f_int,f(u),   u ← u + s δu
/// with s from a backtracking line search on the total potential energy (Armijo). A step
/// that fails (no convergence, inversion, failed factorization) is retried with half the
/// increment. K is factorised with CHOLMOD's supernodal Cholesky, falling back to
/// Eigen's SimplicialLDLT when K is not positive definite. The returned u is always
/// finite: the last converged load step on failure. (Rigid contact is handled by dynamic
/// relaxation only.)
SolveReport solveNewton(const FeModel& model, const BoundaryConditions& bc, Eigen::Matrix3Xd& u,
                        const NewtonOptions& options = {});

}  // namespace brainshift
