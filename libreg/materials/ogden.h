#pragma once
// Ogden hyperelastic solid (the seed's eq. 5) with N terms and a volumetric penalty.
#include <Eigen/Core>
#include <vector>

#include "materials/ogden_kernel.h"
#include "materials/voigt.h"

namespace brainshift {

/// One Ogden term: shear-like modulus μ_p (Pa) and exponent α_p (≠ 0).
struct OgdenTerm {
  double mu;     ///< μ_p, Pa; the initial shear modulus is Σ μ_p
  double alpha;  ///< α_p, dimensionless, ≠ 0 (brain: −4.7)
};

/// Ogden solid in the seed's normalisation, isochoric/volumetric split:
///
///   W = Σ_p 2μ_p/α_p² (λ̄₁^α_p + λ̄₂^α_p + λ̄₃^α_p − 3) + κ/2 (J − 1)²
///     = Σ_p 2μ_p/α_p² (tr C̄^(α_p/2) − 3) + κ/2 (J − 1)²,
///
/// λ̄_i = J^(−1/3) λ_i the deviatoric principal stretches. Written as a matrix function of
/// C̄ the stress and tangent need no distinct eigenvalues:
///
///   S̄ = 2∂W̄/∂C̄ = g(C̄) = Σ_i g(c_i) n_i ⊗ n_i,   g(c) = Σ_p (2μ_p/α_p) c^(α_p/2 − 1)
///   ℂ̄ = 4∂²W̄/∂C̄² = 2 Σ_ij g[c_i, c_j] M_ij ⊗ M_ij,   M_ij = sym(n_i ⊗ n_j)
///
/// (c_i, n_i eigenpairs of C̄, g[·,·] the divided difference, equal to g′ on coincident
/// eigenvalues — so F = I and uniaxial λ₂ = λ₃ are regular points), then S and ℂ follow
/// from isochoric_split.h. Element loops evaluate S̄ without eigenvectors, as a quadratic
/// in dev C̄ (Fixed, ogden_kernel.h). Incompressible uniaxial tension:
///   P₁₁ = Σ_p (2μ_p/α_p) (λ^(α_p − 1) − λ^(−α_p/2 − 1)).
/// Seed brain tissue (0.006 1/s): E ≈ 1200 Pa, μ = E/3 = 400 Pa, α = −4.7.
struct Ogden {
  std::vector<OgdenTerm> terms{{400.0, -4.7}};  ///< at least one term
  double kappa = 20000.0;                       ///< bulk modulus κ, Pa (> 0)

  Ogden() = default;
  /// Throws InputError naming 'terms', 'alpha[p]', 'mu' (Σμ_p ≤ 0) or 'kappa'.
  Ogden(std::vector<OgdenTerm> terms, double kappa);
  /// One-term Ogden from the small-strain Young's modulus E (μ = E/(2(1+ν))), α and ν.
  static Ogden fromYoungPoisson(double E, double alpha, double nu);

  double shearModulus() const;  ///< initial shear modulus Σ μ_p, Pa

  double energy(const Eigen::Matrix3d& C) const;           ///< W(C): energy per reference volume, Pa
  Eigen::Matrix3d stress(const Eigen::Matrix3d& C) const;  ///< S = 2∂W/∂C, Pa
  Matrix6d tangent(const Eigen::Matrix3d& C) const;        ///< ℂ = 4∂²W/∂C∂C (Voigt), Pa

  /// Isochoric parts only (used by the viscoelastic model): S_iso and ℂ_iso.
  Eigen::Matrix3d isochoricStress(const Eigen::Matrix3d& C) const;
  Matrix6d isochoricTangent(const Eigen::Matrix3d& C) const;

  /// Hot-loop form with exactly N terms: branch-free, libm-free P = F S (ogden_kernel.h).
  /// Element loops pick it once per region by the term count (linear_tet_kernel.h).
  template <int N>
  struct Fixed {
    double w[N];   ///< 2μ_p/α_p, Pa
    double k[N];   ///< α_p/2 − 1
    double kappa;  ///< κ, Pa
    /// P = F S from F (row-major 3×3, det F > 0).
    BRAINSHIFT_ALWAYS_INLINE void pk1(const double* F, double* P) const { ogden_kernel::pk1<N>(w, k, kappa, F, P); }
  };
  /// This model as a Fixed<N> (precondition: N == terms.size()).
  template <int N>
  Fixed<N> fixed() const;

  /// P = F S from F (row-major 3×3, det F > 0): Fixed<1> or Fixed<2> for one or two terms,
  /// else F S(FᵀF) through the eigen-decomposition.
  void pk1(const double* F, double* P) const;
};

template <int N>
Ogden::Fixed<N> Ogden::fixed() const {
  Fixed<N> f;
  for (int p = 0; p < N; ++p) {
    f.w[p] = 2.0 * terms[p].mu / terms[p].alpha;
    f.k[p] = 0.5 * terms[p].alpha - 1.0;
  }
  f.kappa = kappa;
  return f;
}

}  // namespace brainshift
