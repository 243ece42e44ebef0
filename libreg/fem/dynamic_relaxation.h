#pragma once
// Adaptive dynamic relaxation (Joldes, Wittek & Miller 2011) for the static equilibrium
// f_int(u) = f_ext: explicit central differences with fictitious (scaled) masses and
// damping tuned to the estimated lowest frequency, stopped by an error bound.
#include <Eigen/Core>
#include <functional>

#include "fem/boundary_conditions.h"
#include "fem/contact.h"
#include "fem/fe_model.h"
#include "fem/solve_report.h"

namespace brainshift {

struct DynamicRelaxationOptions {
  double tolerance = 0.01;    ///< mm: stop when the bound ρ/(1−ρ)·max|Δu| stays below this
  int maxIterations = 200000; ///< step budget, load ramp included
  int loadSteps = 0;          ///< steps of the 10t³−15t⁴+6t⁵ load ramp; 0 = from the two rules below
  /// Automatic ramp (loadSteps = 0): no prescribed node moves more than this × the
  /// smallest element size per step ...
  double rampStepFraction = 0.1;
  /// ... and the ramp lasts at least this many estimated lowest periods (the relaxation
  /// after the ramp damps what a short ramp excites).
  double rampPeriods = 0.25;
  int convergedSteps = 10;    ///< consecutive steps the bound must stay below tolerance
  double safetyFactor = 1.5;  ///< stop when safetyFactor × bound < tolerance (the bound assumes one dominant mode)
  /// ... and when the out-of-balance force at free, non-contact DOFs (on a surface with a
  /// continuous normal, contact nodes too: tangential where pressed) is at most this × the
  /// force scale (largest load or reaction): the bound reads the increments, which stall
  /// where mass scaling made nodes heavy (slivers), while their residual stays large
  double residualTolerance = 1e-3;
  double timeStepScale = 1.0; ///< multiplies the step from λmax (for tests of the Diverged status; stable up to about 1/√(true λmax / bound) after back-offs)
  int recheckInterval = 200;  ///< steps between stable-step re-checks at the current deformation
  int estimateInterval = 10;  ///< steps per Rayleigh-quotient estimate of the lowest frequency
  int maxEigenIterations = 20;  ///< power iterations estimating λmax(M⁻¹K) (0: use the rigorous element bound, 1)
  int recheckEigenIterations = 3;  ///< power iterations, continuing from the last, at each stable-step re-check
  double maxEigenSafety = 1.3;  ///< step from safety × the estimate (≤ the bound); on instability it backs off to the bound
  /// Stiffness-scaled masses: m_i at least s·max_c K_(i,c)(i,c) at rest (Jacobi scaling;
  /// FeModel::restStiffnessDiagonal), s = the 99th percentile of m_i / max_c K_ii over
  /// nodes with a free DOF (the element-bound masses alone let a few small-mass nodes set
  /// λmax). false: element bounds only.
  bool stiffnessMasses = true;
  bool verbose = false;       ///< progress on stderr
  /// Called every 50 steps with the estimated fraction done: the load ramp is the first
  /// 30 %, then log(bound₀/bound)/log(bound₀/tolerance) of the rest (for progress bars).
  std::function<void(double fraction)> progress;
  ContactConstraint contact;  ///< frictionless contact with a rigid surface (none when contact.surface is null)
};

/// Solves for the static displacement u (mm, 3×nodeCount; output only, starts from 0).
/// Always returns a finite u: on Diverged the last checkpoint, on InvertedElement the
/// last state before the inversion.
///
/// Per step n (pseudo-time step 1, lumped fictitious masses M):
///   Δu^(n+1) = β Δu^n + α M⁻¹ (s_n f_ext − f_int(u^n)),   u^(n+1) = u^n + Δu^(n+1)
///   α = 4/(√λmax + √λmin)²,  β = ((√λmax − √λmin)/(√λmax + √λmin))²
/// (central differences with damping c: α = 2Δt²/(2+cΔt), β = (2−cΔt)/(2+cΔt), optimal
/// c = 2ω_min). Masses are scaled per element so that λmax(M_e⁻¹K_e) ≤ 1 by the element
/// bound of FeModel::stiffnessBound (smallest-altitude-like geometry × dilatational and
/// deviatoric moduli) — every element then runs at the same, stable step — and are
/// increased when a re-check at the current deformation finds an element that stiffened
/// or shrank (Ogden α = −4.7 in compression). With stiffnessMasses, a node's mass is the
/// larger of that and s·max_c K_ii at rest: heavier masses only lower λmax(M⁻¹K), so the
/// bound λmax ≤ 1 still holds. The element bound overestimates λmax (several
/// times for averaged-pressure tets), so λmax is estimated by power iteration with Rayleigh
/// quotients of K v = (f_int(u ± εv) − f_int(u))/(±ε) (signs alternating: bi-modular stiffness is
/// one-sided), taken ×maxEigenSafety, re-estimated at every re-check (where the element bound is
/// re-evaluated only for tets whose F moved by more than 0.03 since); should the iteration
/// still go unstable (or invert an element, or go non-finite) it restarts from the last
/// checkpoint with λmax doubled, up to the rigorous bound. λmin is re-estimated from the Rayleigh
/// quotient Δuᵀ(f_int^n − f_int^(n−1)) / ΔuᵀMΔu over windows of steps. Prescribed
/// displacements and loads follow s(t) = 10t³ − 15t⁴ + 6t⁵ over loadSteps, then stay; an
/// element inverted on the automatic ramp starts the solve over with a ramp 5× slower per
/// step and 4× longer in periods (once; the message says so).
/// Stop: safetyFactor·ρ/(1−ρ)·max|Δu| < tolerance for convergedSteps steps after the ramp,
/// with ρ the larger of the observed decay rate of max|Δu| and the iteration's rate on a mode
/// of eigenvalue min(λmin estimate, quarter-wave guess (πh/4L)² λmax; h the median element
/// size, L the model's largest extent) — the larger root modulus of
/// z² − (1 + β − αλ) z + β, √β once the estimate is below the guess. A mode the increments
/// do not show yet is overdamped by an overestimated λmin, and slow; it is still bounded
/// (with skull contact the first quotients after the ramp can overestimate λmin several times),
/// and max|r| over free non-contact DOFs ≤ residualTolerance · max(|f_ext|, |reactions|)
/// (on a surface with a continuous normal, RigidSurface::continuousNormal, also over the
/// contact nodes: tangential r where they press on it, all of r where they do not).
/// On a contact surface with a continuous normal, a node pressed with force p onto it where
/// its tangential curvature is κ gains the sliding stiffness p κ, which λmax(M⁻¹K) does not
/// include: at every re-check interval its mass is raised to at least p κ / (m λmax),
/// m = min(0.2, 1 − 1/maxEigenSafety) (else it flips across a sharply rounded edge every
/// step, a bounded 2-cycle).
SolveReport solveDynamicRelaxation(const FeModel& model, const BoundaryConditions& bc, Eigen::Matrix3Xd& u,
                                   const DynamicRelaxationOptions& options = {});

/// The load ramp s(t) = 10t³ − 15t⁴ + 6t⁵ for t ∈ [0, 1] (0 before, 1 after).
double smoothRamp(double t);

}  // namespace brainshift
