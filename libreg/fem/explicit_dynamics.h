#pragma once
// Explicit dynamics for time-dependent scenes: central differences with the real lumped
// mass, mass-proportional damping, the stable step from the element stiffness bound, and
// viscoelastic internal variables (Total Lagrangian explicit dynamics, Miller et al. 2007).
#include <Eigen/Core>
#include <vector>

#include "fem/boundary_conditions.h"
#include "fem/contact.h"
#include "fem/fe_model.h"
#include "fem/solve_report.h"

namespace brainshift {

/// Time history h(t) of a load or prescribed displacement: value(t) = amplitude × h(t).
struct TimeHistory {
  enum class Shape {
    SmoothRamp,  ///< h = s(t/T), s(x) = 10x³ − 15x⁴ + 6x⁵, then 1 (zero velocity and acceleration at both ends)
    LinearRamp,  ///< h = t/T, then 1 (constant rate: amplitude/T per second)
    Constant,    ///< h = 1 from t = 0 (a step)
  };
  Shape shape = Shape::SmoothRamp;  ///< shape of the ramp
  double rampTime = 0;              ///< T, s: duration of the ramp, then hold (≤ 0 acts as Constant)
  double value(double t) const;     ///< h(t)
};

/// What to record along the solve.
struct ExplicitHistoryOptions {
  bool enabled = false;           ///< record samples at all
  double interval = 0;            ///< s between samples; 0 = every step
  bool energy = false;            ///< also the strain energy Π(u) (one extra element pass per sample)
  std::vector<int> trackedNodes;  ///< nodes whose displacement is recorded
};

/// One sample of the history.
struct ExplicitSample {
  double time = 0;                                      ///< t, s
  double timeStep = 0;                                  ///< Δt in use, s
  Eigen::Vector3d reaction = Eigen::Vector3d::Zero();   ///< Σ over the constrained DOFs of the reaction nodes of
                                                        ///< f_int − f_ext + m·a: the force the supports exert on them, µN
  double kinetic = 0;                                   ///< ½ Σ m |v|², µJ (v at the sample time: mean of the half steps)
  double strain = 0;                                    ///< Π(u) when ExplicitHistoryOptions::energy, µJ (relaxed response
                                                        ///< for viscoelastic regions)
  Eigen::Matrix3Xd tracked;                             ///< u of the tracked nodes, mm (3×trackedNodes)
};

struct ExplicitDynamicsOptions {
  double endTime = 1.0;           ///< s: simulated time
  double damping = 0.0;           ///< a, 1/s: mass-proportional damping C = a·M (a mode decays as e^(−a t/2))
  double safetyFactor = 0.9;      ///< Δt = safety · 2/√λ̂max, λ̂max ≥ λmax(M⁻¹K) the element bound
  double timeStep = 0;            ///< s: fixed Δt instead of the stable estimate (no re-checks; for tests); 0 = automatic
  double massScale = 1.0;         ///< density multiplier (mass scaling for quasi-static rates: Δt grows as √massScale)
  int recheckInterval = 100;      ///< steps between stable-step re-checks at the current deformation
  double explodeFactor = 10.0;    ///< Diverged when max|u| exceeds this × the model's extent
  long long maxSteps = 100000000; ///< step budget (MaxIterations when exhausted); InputError up front when
                                  ///< endTime / the first stable step exceeds it
  TimeHistory displacementHistory;  ///< of the prescribed displacements (fixed nodes stay at zero)
  TimeHistory loadHistory;          ///< of the forces and gravity
  std::vector<int> reactionNodes;   ///< nodes summed in ExplicitSample::reaction; empty = the prescribed nodes with a
                                    ///< non-zero displacement
  ExplicitHistoryOptions history;   ///< what to record
  Eigen::Matrix3Xd initialDisplacement;  ///< u(0) on free DOFs, mm (empty = zero)
  Eigen::Matrix3Xd initialVelocity;      ///< v(0) on free DOFs, mm/s (empty = zero)
  ContactConstraint contact;      ///< frictionless rigid contact (none when contact.surface is null)
  bool verbose = false;           ///< progress on stderr
};

struct ExplicitDynamicsResult {
  SolveReport report;                  ///< Converged = reached endTime; Diverged on a non-finite or exploding
                                       ///< state (|u| > explodeFactor × extent, or 10 consecutive growing,
                                       ///< sign-alternating increments — the signature of a step above the
                                       ///< critical one — also when that blow-up inverts an element);
                                       ///< InvertedElement with its id otherwise; iterations = steps taken
  double time = 0;                     ///< time reached, s
  double initialTimeStep = 0;          ///< s
  double minTimeStep = 0;              ///< smallest Δt used (re-checks shrink it under compression), s
  Eigen::Matrix3Xd velocity;           ///< v at the returned state, mm/s
  std::vector<ExplicitSample> history; ///< samples at t = 0, every interval, and the end
};

/// Integrates M ü + a M u̇ + f_int(u, history) = h_L(t) f_ext from t = 0 to endTime (u in mm,
/// 3×nodeCount, output). Central differences (velocity at half steps):
///   v^(n+½) = [(1 − aΔt/2) v^(n−½) + Δt M⁻¹ (h_L f_ext − f_int(u^n))] / (1 + aΔt/2)
///   u^(n+1) = u^n + Δt v^(n+½);  constrained DOFs follow h_D(t) × their value.
/// Stable for Δt ≤ 2/√λmax(M⁻¹K); Δt = safety · 2 / √max_e(β_e/(ρ_e·massScale)), β_e from
/// FeModel::stiffnessBound (≈ L_e/c_e with c_e = √((λ+2μ)/ρ) the dilatational wave speed;
/// instantaneous moduli for viscoelastic regions), re-checked every recheckInterval steps
/// and reduced when elements stiffen (Ogden α < 0 in compression). Viscoelastic regions
/// carry internal variables (fem/viscoelastic_state.h) advanced every step.
/// The returned u is always finite: on Diverged/InvertedElement the last good state.
/// Throws InputError for bad boundary conditions or options (naming the option).
ExplicitDynamicsResult solveExplicitDynamics(const FeModel& model, const BoundaryConditions& bc, Eigen::Matrix3Xd& u,
                                             const ExplicitDynamicsOptions& options = {});

/// The stable-step estimate 2/√max_e(β_e/(ρ_e·massScale)) at displacement u (s), without the safety factor.
double stableTimeStep(const FeModel& model, const Eigen::Matrix3Xd& u, double massScale = 1.0);

}  // namespace brainshift
