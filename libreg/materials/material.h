#pragma once
// The closed set of constitutive models, and the few queries every caller needs.
#include <Eigen/Core>
#include <string>
#include <variant>

#include "materials/bimodular.h"
#include "materials/linear_elastic.h"
#include "materials/neo_hookean.h"
#include "materials/ogden.h"
#include "materials/ogden_viscoelastic.h"

namespace brainshift {

/// Any constitutive model. Solvers dispatch on it once per material region.
using Material = std::variant<LinearElastic, NeoHookean, Bimodular, Ogden, OgdenViscoelastic>;

/// Short name for reports ("neo-Hookean", "Ogden", ...).
std::string materialName(const Material& m);

/// Small-strain moduli at the reference state (λ, μ), Pa. For the bi-modular solid μ is
/// the stiffer of μ_c, μ_t; for the viscoelastic solid the instantaneous moduli.
struct SmallStrainModuli {
  double lambda;  ///< Lamé λ = κ − 2μ/3, Pa
  double mu;      ///< shear modulus μ, Pa
  double pWave() const { return lambda + 2 * mu; }  ///< dilatational modulus λ + 2μ, Pa
};
SmallStrainModuli smallStrainModuli(const Material& m);

/// The same law k times stiffer: every modulus (μ's, κ, λ) times k, so W → k W and S → k S
/// at every C, with ν, Ogden exponents and the relaxation spectrum unchanged. Throws
/// InputError naming 'k' unless k > 0 and finite.
Material scaledStiffness(const Material& m, double k);

/// True for models that are not frame-invariant (linear elasticity).
inline bool isSmallStrain(const Material& m) { return std::holds_alternative<LinearElastic>(m); }

/// First Piola–Kirchhoff stress P = F S(FᵀF) (hyperelastic) or σ(sym F − I) (linear).
/// Viscoelastic: the fully relaxed response. Pa.
Eigen::Matrix3d firstPiola(const Material& m, const Eigen::Matrix3d& F);

}  // namespace brainshift
