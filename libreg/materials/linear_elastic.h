#pragma once
// Small-strain linear elasticity — for comparison only.
#include <Eigen/Core>

#include "materials/fast_math.h"
#include "materials/voigt.h"

namespace brainshift {

/// Isotropic linear elasticity (Hooke's law on the small strain ε = sym(F) − I):
///
///   W(ε) = λ/2 (tr ε)² + μ ε:ε,   σ = ∂W/∂ε = λ tr ε I + 2μ ε,   𝔻 = ∂σ/∂ε (constant)
///
/// UNFIT FOR BRAIN SHIFT: ε is not objective, so a rigid rotation produces spurious
/// stress (a 90° rotation gives σ = −2(λ+μ) on the rotated plane), and brain shift is a
/// large deformation plus rigid motion (DESIGN.md §1). Kept to show that failure and for
/// textbook comparisons; in the solver it is a small-strain element (P := σ).
struct LinearElastic {
  double lambda = 0.0;  ///< Lamé's first parameter λ, Pa (> −2μ/3)
  double mu = 1000.0;   ///< shear modulus μ, Pa (> 0)

  LinearElastic() = default;
  /// Throws InputError naming 'mu' or 'lambda' (requires μ > 0 and bulk λ + 2μ/3 > 0).
  LinearElastic(double lambda, double mu);
  /// From Young's modulus E (> 0) and ν (−1 < ν < 0.5).
  static LinearElastic fromYoungPoisson(double E, double nu);

  double energy(const Eigen::Matrix3d& eps) const;           ///< W(ε), Pa
  Eigen::Matrix3d stress(const Eigen::Matrix3d& eps) const;  ///< σ(ε), Pa
  Matrix6d tangent() const;                                  ///< 𝔻 (Voigt), Pa

  /// Hot-loop P := σ(sym(F) − I) from F (row-major 3×3).
  BRAINSHIFT_ALWAYS_INLINE void pk1(const double* F, double* P) const {
    const double tr = F[0] + F[4] + F[8] - 3.0;
    const double s01 = mu * (F[1] + F[3]), s02 = mu * (F[2] + F[6]), s12 = mu * (F[5] + F[7]);
    P[0] = lambda * tr + 2.0 * mu * (F[0] - 1.0); P[1] = s01; P[2] = s02;
    P[3] = s01; P[4] = lambda * tr + 2.0 * mu * (F[4] - 1.0); P[5] = s12;
    P[6] = s02; P[7] = s12; P[8] = lambda * tr + 2.0 * mu * (F[8] - 1.0);
  }
};

}  // namespace brainshift
