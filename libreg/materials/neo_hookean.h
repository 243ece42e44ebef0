#pragma once
// Compressible neo-Hookean solid (decoupled form).
#include <Eigen/Core>

#include "materials/fast_math.h"
#include "materials/voigt.h"

namespace brainshift {

/// Neo-Hookean solid, isochoric/volumetric split (Holzapfel 2000, eq. 6.148):
///
///   W(C) = μ/2 (Ī₁ − 3) + κ/2 (J − 1)²,   Ī₁ = J^(−2/3) tr C,  J = √det C
///   S    = 2∂W/∂C = μ J^(−2/3) (I − ⅓ tr C · C⁻¹) + J κ (J − 1) C⁻¹
///   P    = F S   = μ J^(−2/3) (F − ⅓ I₁ F⁻ᵀ) + J κ (J − 1) F⁻ᵀ
///   ℂ    = 4∂²W/∂C∂C: isochoric part with S̄ = μ I, ℂ̄ = 0 (isochoric_split.h)
///
/// Incompressible uniaxial tension (λ₁ = λ, λ₂ = λ₃ = λ^(−½)): P₁₁ = μ (λ − λ⁻²).
/// Literature values for brain parenchyma: E = 3000 Pa, ν = 0.49 (DESIGN.md §6).
struct NeoHookean {
  double mu = 1000.0;      ///< shear modulus μ, Pa (> 0)
  double kappa = 50000.0;  ///< bulk modulus κ, Pa (> 0)

  NeoHookean() = default;
  /// Throws InputError naming 'mu' or 'kappa' if not finite and > 0.
  NeoHookean(double mu, double kappa);
  /// From Young's modulus E (Pa, > 0) and Poisson's ratio ν (−1 < ν < 0.5).
  static NeoHookean fromYoungPoisson(double E, double nu);

  double energy(const Eigen::Matrix3d& C) const;            ///< W(C): energy per reference volume, Pa
  Eigen::Matrix3d stress(const Eigen::Matrix3d& C) const;   ///< S = 2∂W/∂C, Pa
  Matrix6d tangent(const Eigen::Matrix3d& C) const;         ///< ℂ = 4∂²W/∂C∂C (Voigt, voigt.h), Pa

  /// Hot-loop first Piola–Kirchhoff stress P = F S from F (row-major 3×3, J = det F > 0).
  /// Branch-free and libm-free so that element loops vectorise.
  void pk1(const double* F, double* P) const;
};

BRAINSHIFT_ALWAYS_INLINE void NeoHookean::pk1(const double* F, double* P) const {
  // cof(F) = J F⁻ᵀ (row-major), J = det F.
  const double c0 = F[4] * F[8] - F[5] * F[7], c1 = F[5] * F[6] - F[3] * F[8], c2 = F[3] * F[7] - F[4] * F[6];
  const double c3 = F[2] * F[7] - F[1] * F[8], c4 = F[0] * F[8] - F[2] * F[6], c5 = F[1] * F[6] - F[0] * F[7];
  const double c6 = F[1] * F[5] - F[2] * F[4], c7 = F[2] * F[3] - F[0] * F[5], c8 = F[0] * F[4] - F[1] * F[3];
  const double J = F[0] * c0 + F[1] * c1 + F[2] * c2;
  double I1 = 0;
#pragma GCC unroll 9
  for (int i = 0; i < 9; ++i) I1 += F[i] * F[i];
  const double Jm13 = invCbrt(J), Jm23 = Jm13 * Jm13, Jinv = Jm23 * Jm13;
  const double a = mu * Jm23;                                  // coefficient of F
  const double b = (kappa * (J - 1.0) * J - a * I1 * (1.0 / 3.0)) * Jinv;  // coefficient of cof F
  P[0] = a * F[0] + b * c0; P[1] = a * F[1] + b * c1; P[2] = a * F[2] + b * c2;
  P[3] = a * F[3] + b * c3; P[4] = a * F[4] + b * c4; P[5] = a * F[5] + b * c5;
  P[6] = a * F[6] + b * c6; P[7] = a * F[7] + b * c7; P[8] = a * F[8] + b * c8;
}

}  // namespace brainshift
