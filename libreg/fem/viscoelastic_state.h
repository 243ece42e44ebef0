#pragma once
// Internal variables of the viscoelastic regions for time-dependent solves (explicit
// dynamics). FeModel::internalForce evaluates viscoelastic regions with their fully relaxed
// response; this separate path adds the viscous overstress of the current step, so the
// elastic hot loop is untouched.
//
// With the relaxed stress S∞ = g∞ S_e,iso + S_vol evaluated by FeModel, the step stress of
// OgdenViscoelastic is S = S∞ + ΔS, the overstress
//   ΔS = S_step(C; state, Δt) − S∞(C) = (γ̄(Δt) − g∞) S_e,iso(C) + Q(state, Δt)
// (isochoric only, so nodal pressure averaging is unaffected), with nodal forces
//   Δf_a = Σ_q w_q V0 F ΔS ∂N_a/∂X.
#include <Eigen/Core>
#include <vector>

#include "fem/fe_model.h"
#include "materials/ogden_viscoelastic.h"

namespace brainshift {

/// One OgdenViscoelastic::State per quadrature point of every element of a viscoelastic
/// region (struct of arrays, element-major).
struct ViscoelasticState {
  std::vector<int> elements;                   ///< mesh ids of the viscoelastic elements
  std::vector<int> region;                     ///< index into FeModel::regions() per entry of `elements`
  int pointsPerElement = 1;                    ///< quadrature points: 1 (linear tets) or 4 (quadratic)
  std::vector<OgdenViscoelastic::State> point; ///< elements.size() × pointsPerElement, zero = reference state

  bool empty() const { return elements.empty(); }
};

/// State of `model` in its reference configuration (empty when no region is viscoelastic).
ViscoelasticState makeViscoelasticState(const FeModel& model);

/// f += viscous overstress forces (µN, 3×nodeCount) of a step of length dt (s) ending at u
/// (mm), from the committed state. Call after FeModel::internalForce(u, f, ·).
void addViscousOverstress(const FeModel& model, const ViscoelasticState& state, const Eigen::Matrix3Xd& u, double dt,
                          Eigen::Matrix3Xd& f);

/// Commits the step: advances every internal variable to the state at u after dt.
void commitViscoelasticState(const FeModel& model, ViscoelasticState& state, const Eigen::Matrix3Xd& u, double dt);

}  // namespace brainshift
