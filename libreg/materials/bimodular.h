#pragma once
// Bi-modular (tension/compression asymmetric) hyperelastic solid for registration.
#include <Eigen/Core>
#include <cmath>

#include "materials/fast_math.h"
#include "materials/voigt.h"

namespace brainshift {

/// Bi-modular solid: a neo-Hookean whose shear modulus depends on the *mode* of the
/// isochoric deformation, measured by a Lode parameter — isotropic (a function of the
/// invariants of C), objective, and with continuous stress everywhere:
///
///   W(C) = ½ M(ξ) (Ī₁ − 3) + κ/2 (J − 1)²,   C̄ = J^(−2/3) C,  Ī₁ = tr C̄
///   T = C̄ − C̄⁻¹ (= 2 sinh(2 E_H), E_H the Hencky strain),  d = dev T
///   J₂ = ½ d:d,  J₃ = det d,  ξ = (3√3/2) J₃ / J₂^(3/2) ∈ [−1, 1]
///   M(ξ) = μ̄ + b ξ + c (ξ² − 1),  μ̄ = (μ_t + μ_c)/2,  b = (μ_t − μ_c)/2,  c = −|μ_c − μ_t|/16
///
/// ξ = +1 for every axisymmetric elongation (two equal smaller principal stretches), −1
/// for every axisymmetric shortening, 0 for pure shear. At ξ = ±1, ∂ξ/∂C = 0, so in
/// uniaxial tension and compression the model *is* neo-Hookean with μ_t resp. μ_c:
/// incompressible P₁₁ = (E/3)(λ − λ⁻²), E = 3μ switched at λ = 1 (initial slopes 3μ_c, 3μ_t).
/// Stress (isochoric_split.h):  S̄ = 2∂W̄/∂C̄ = M I + (Ī₁ − 3) M′(ξ) H,
///   H = ∂ξ/∂C̄ = H_T + C̄⁻¹ H_T C̄⁻¹,  H_T = ∂ξ/∂T = (3√3/2) J₂^(−3/2) [dev(d²) − (3J₃/2J₂) d].
/// The mode term is O(|d|) near d = 0, so S is continuous everywhere: no stress jump when
/// a point passes between "compression" and "extension". The tangent is bounded but
/// direction dependent at C̄ = I (slopes differ in tension and compression); there the
/// isotropic tangent with M(0) is returned. Measuring the mode on T rather than on C̄
/// keeps the law strongly elliptic at finite strain (checked to |E_H| = 0.5 in every
/// mode); the quadratic M keeps it convex at small strain for 1/2.2 ≤ μ_c/μ_t ≤ 2.2 (the
/// seed's ratio is 2). Defaults: the seed's E_c = 1800 Pa, E_t = 900 Pa, ν = 0.49.
struct Bimodular {
  double muCompression = 1800.0 / 2.98;       ///< μ_c, Pa (uniaxial-compression shear modulus)
  double muExtension = 900.0 / 2.98;          ///< μ_t, Pa (uniaxial-extension shear modulus)
  double kappa = 1350.0 / (3.0 * 0.02);       ///< bulk modulus κ, Pa

  Bimodular() = default;
  /// Throws InputError naming 'mu_compression', 'mu_extension', 'kappa' or the ratio.
  Bimodular(double muCompression, double muExtension, double kappa);
  /// From Young's moduli in compression/extension (Pa) and ν: μ = E/(2(1+ν)),
  /// κ = Ē/(3(1−2ν)) with Ē the mean of the two.
  static Bimodular fromYoungPoisson(double Ecompression, double Eextension, double nu);

  double modeModulus(double xi) const;  ///< M(ξ), Pa

  double energy(const Eigen::Matrix3d& C) const;           ///< W(C): energy per reference volume, Pa
  Eigen::Matrix3d stress(const Eigen::Matrix3d& C) const;  ///< S = 2∂W/∂C, Pa
  Matrix6d tangent(const Eigen::Matrix3d& C) const;        ///< ℂ = 4∂²W/∂C∂C (Voigt), Pa

  /// Hot-loop P = F S from F (row-major 3×3, det F > 0); branch-free, libm-free.
  void pk1(const double* F, double* P) const;

  /// J₂ below which dev C̄ is treated as exactly zero (ξ := 0).
  static constexpr double kIsotropicJ2 = 1e-40;
};

BRAINSHIFT_ALWAYS_INLINE void Bimodular::pk1(const double* F, double* P) const {
  // C = Fᵀ F (symmetric), I₁ = tr C, D = dev C (for Ī₁ − 3).
  const double C00 = F[0] * F[0] + F[3] * F[3] + F[6] * F[6], C11 = F[1] * F[1] + F[4] * F[4] + F[7] * F[7];
  const double C22 = F[2] * F[2] + F[5] * F[5] + F[8] * F[8], C12 = F[1] * F[2] + F[4] * F[5] + F[7] * F[8];
  const double C02 = F[0] * F[2] + F[3] * F[5] + F[6] * F[8], C01 = F[0] * F[1] + F[3] * F[4] + F[6] * F[7];
  const double I1 = C00 + C11 + C22, m = I1 * (1.0 / 3.0);
  const double D00 = C00 - m, D11 = C11 - m, D22 = C22 - m;
  const double J2D = 0.5 * (D00 * D00 + D11 * D11 + D22 * D22) + C12 * C12 + C02 * C02 + C01 * C01;
  const double J3D = D00 * (D11 * D22 - C12 * C12) - C01 * (C01 * D22 - C12 * C02) + C02 * (C01 * C12 - D11 * C02);
  // cof(F) = J F⁻ᵀ, J = det F
  const double c0 = F[4] * F[8] - F[5] * F[7], c1 = F[5] * F[6] - F[3] * F[8], c2 = F[3] * F[7] - F[4] * F[6];
  const double c3 = F[2] * F[7] - F[1] * F[8], c4 = F[0] * F[8] - F[2] * F[6], c5 = F[1] * F[6] - F[0] * F[7];
  const double c6 = F[1] * F[5] - F[2] * F[4], c7 = F[2] * F[3] - F[0] * F[5], c8 = F[0] * F[4] - F[1] * F[3];
  const double J = F[0] * c0 + F[1] * c1 + F[2] * c2;
  const double Jm13 = invCbrt(J), Jm23 = Jm13 * Jm13, Jinv = Jm23 * Jm13, J23 = J * Jm13;
  // C̄⁻¹ = J^(2/3) C⁻¹ = J^(2/3) cof(C) / J²  (symmetric)
  const double s = J23 * Jinv * Jinv;
  const double B00 = s * (C11 * C22 - C12 * C12), B11 = s * (C00 * C22 - C02 * C02), B22 = s * (C00 * C11 - C01 * C01);
  const double B12 = s * (C01 * C02 - C00 * C12), B02 = s * (C01 * C12 - C11 * C02), B01 = s * (C02 * C12 - C01 * C22);
  // T = C̄ − C̄⁻¹, d = dev T
  const double T00 = Jm23 * C00 - B00, T11 = Jm23 * C11 - B11, T22 = Jm23 * C22 - B22;
  const double d12 = Jm23 * C12 - B12, d02 = Jm23 * C02 - B02, d01 = Jm23 * C01 - B01;
  const double tm = (T00 + T11 + T22) * (1.0 / 3.0);
  const double d00 = T00 - tm, d11 = T11 - tm, d22 = T22 - tm;
  const double J2 = 0.5 * (d00 * d00 + d11 * d11 + d22 * d22) + d12 * d12 + d02 * d02 + d01 * d01;
  const double J3 = d00 * (d11 * d22 - d12 * d12) - d01 * (d01 * d22 - d12 * d02) + d02 * (d01 * d12 - d11 * d02);
  // Lode parameter ξ and H_T = ∂ξ/∂T; the mode term vanishes at d = 0.
  const bool aniso = J2 > kIsotropicJ2;
  const double r = 1.0 / (aniso ? J2 : 1.0), k = 2.598076211353316 * r * std::sqrt(r);  // (3√3/2) J₂^(−3/2)
  const double xi = aniso ? k * J3 : 0.0;
  const double q = 1.5 * J3 * r, hs = aniso ? k : 0.0, t = (2.0 / 3.0) * J2;
  const double E00 = d00 * d00 + d01 * d01 + d02 * d02, E11 = d01 * d01 + d11 * d11 + d12 * d12;
  const double E22 = d02 * d02 + d12 * d12 + d22 * d22, E12 = d01 * d02 + d11 * d12 + d12 * d22;
  const double E02 = d00 * d02 + d01 * d12 + d02 * d22, E01 = d00 * d01 + d01 * d11 + d02 * d12;
  const double h00 = hs * (E00 - t - q * d00), h11 = hs * (E11 - t - q * d11), h22 = hs * (E22 - t - q * d22);
  const double h12 = hs * (E12 - q * d12), h02 = hs * (E02 - q * d02), h01 = hs * (E01 - q * d01);
  // H = H_T + C̄⁻¹ H_T C̄⁻¹ : first G = H_T C̄⁻¹ (full), then C̄⁻¹ G (symmetric result)
  const double G00 = h00 * B00 + h01 * B01 + h02 * B02, G01 = h00 * B01 + h01 * B11 + h02 * B12,
               G02 = h00 * B02 + h01 * B12 + h02 * B22;
  const double G10 = h01 * B00 + h11 * B01 + h12 * B02, G11 = h01 * B01 + h11 * B11 + h12 * B12,
               G12 = h01 * B02 + h11 * B12 + h12 * B22;
  const double G20 = h02 * B00 + h12 * B01 + h22 * B02, G21 = h02 * B01 + h12 * B11 + h22 * B12,
               G22 = h02 * B02 + h12 * B12 + h22 * B22;
  const double H00 = h00 + B00 * G00 + B01 * G10 + B02 * G20, H11 = h11 + B01 * G01 + B11 * G11 + B12 * G21;
  const double H22 = h22 + B02 * G02 + B12 * G12 + B22 * G22, H12 = h12 + B01 * G02 + B11 * G12 + B12 * G22;
  const double H02 = h02 + B00 * G02 + B01 * G12 + B02 * G22, H01 = h01 + B00 * G01 + B01 * G11 + B02 * G21;
  // Ī₁ − 3 without cancellation: a = Ī₁/3, a³ − a J̄₂ + J̄₃ = det C̄ = 1 (J̄ = invariants of dev C̄).
  const double a = Jm23 * m, Jb2 = Jm23 * Jm23 * J2D, Jb3 = Jm23 * Jm23 * Jm23 * J3D;
  const double beta = 3.0 * (a * Jb2 - Jb3) / (a * a + a + 1.0);
  const double mbar = 0.5 * (muExtension + muCompression), bb = 0.5 * (muExtension - muCompression);
  const double cc = -std::abs(muCompression - muExtension) * (1.0 / 16.0);
  const double M = mbar + bb * xi + cc * (xi * xi - 1.0), g = beta * (bb + 2.0 * cc * xi);
  // S̄ = M I + g H;  S̄:C = M I₁ + g H:C
  const double HC = H00 * C00 + H11 * C11 + H22 * C22 + 2.0 * (H12 * C12 + H02 * C02 + H01 * C01);
  const double SC = M * I1 + g * HC;
  // P = J^(−2/3) [F S̄ − ⅓ (S̄:C) F⁻ᵀ] + J κ (J − 1) F⁻ᵀ
  const double af = M * Jm23, gf = g * Jm23;
  const double bf = (kappa * (J - 1.0) * J - Jm23 * SC * (1.0 / 3.0)) * Jinv;
  const double Hm[9] = {H00, H01, H02, H01, H11, H12, H02, H12, H22};
  const double cof[9] = {c0, c1, c2, c3, c4, c5, c6, c7, c8};
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
#pragma GCC unroll 3
    for (int j = 0; j < 3; ++j) {
      const double FH = F[3 * i] * Hm[j] + F[3 * i + 1] * Hm[3 + j] + F[3 * i + 2] * Hm[6 + j];
      P[3 * i + j] = af * F[3 * i + j] + gf * FH + bf * cof[3 * i + j];
    }
  }
}

}  // namespace brainshift
