#pragma once
// Ogden hyper-viscoelastic solid (the seed's eqs. 1–2, Table 1).
#include <Eigen/Core>
#include <vector>

#include "materials/ogden.h"
#include "materials/voigt.h"

namespace brainshift {

/// One Prony term of the relaxation function: fraction g_k of the instantaneous modulus
/// that relaxes with time constant τ_k.
struct PronyTerm {
  double g;    ///< g_k, dimensionless, ≥ 0, Σ g_k < 1
  double tau;  ///< τ_k, s, > 0
};

/// Quasi-linear viscoelastic Ogden solid. The shear moduli of the Ogden terms relax as
///
///   μ(t) = μ0 [1 − Σ_k g_k (1 − e^(−t/τ_k))] = μ0 [g∞ + Σ_k g_k e^(−t/τ_k)],  g∞ = 1 − Σ g_k,
///
/// i.e. the isochoric stress is the hereditary integral of the instantaneous-elastic
/// isochoric stress S_e(C) = J^(−2/3) DEV S̄ of `elastic` (the volumetric part is elastic):
///
///   S(t) = ∫₀ᵗ [g∞ + Σ g_k e^(−(t−s)/τ_k)] dS_e/ds ds + S_vol
///        = g∞ S_e(t) + Σ_k g_k h_k(t) + S_vol,   h_k = ∫₀ᵗ e^(−(t−s)/τ_k) dS_e
///
/// with the internal variables h_k advanced over a step Δt by the exact recursion for a
/// linear-in-time S_e (unconditionally stable, second order):
///
///   h_k ← e_k h_k + γ_k (S_e(C_{n+1}) − S_e(C_n)),  e_k = e^(−Δt/τ_k), γ_k = (1 − e_k)/(Δt/τ_k).
///
/// For a fixed history the step stress is S = γ̄ S_e(C) + Q + S_vol (γ̄ = g∞ + Σ g_k γ_k,
/// Q constant), the exact gradient of the algorithmic energy γ̄ W̄_e + U + ½ Q:C; the
/// algorithmic tangent is γ̄ ℂ_e,iso + ℂ_vol. Δt → ∞ gives the fully relaxed response
/// (shear moduli g∞ μ_p), Δt → 0 the instantaneous one.
/// Seed (Miller & Chinzei): μ0 = 842 Pa, α = −4.7, g = 0.450/0.365, τ = 0.5 s/50 s.
struct OgdenViscoelastic {
  static constexpr int kMaxTerms = 4;  ///< Prony terms supported (fixed-size state)
  /// Internal variables of one material point: column 0 = S_e at the last committed
  /// step, column 1+k = h_k (all in Voigt component form). Zero in the reference state.
  using State = Eigen::Matrix<double, 6, kMaxTerms + 1>;

  Ogden elastic{{{842.0, -4.7}}, 2.0 * 842.0 * 1.49 / 0.06};  ///< instantaneous response (μ0, α, κ)
  std::vector<PronyTerm> prony{{0.450, 0.5}, {0.365, 50.0}};  ///< relaxation spectrum

  OgdenViscoelastic() = default;
  /// Throws InputError naming 'prony', 'g[k]', 'tau[k]' (g ≥ 0, τ > 0, Σ g < 1, ≤ 4 terms).
  OgdenViscoelastic(Ogden elastic, std::vector<PronyTerm> prony);
  /// The seed's brain model with volumetric modulus from ν: κ = 2μ0(1+ν)/(3(1−2ν)).
  static OgdenViscoelastic seedBrain(double nu = 0.49);

  double gInfinity() const;              ///< g∞ = 1 − Σ g_k
  double relaxation(double t) const;     ///< μ(t)/μ0
  Ogden longTerm() const;                ///< fully relaxed Ogden solid (μ_p g∞)

  /// Stress at the end of a step of length dt (s) ending at C, from the committed state.
  Eigen::Matrix3d stress(const Eigen::Matrix3d& C, const State& s, double dt) const;
  /// Algorithmic tangent 2 ∂S/∂C of that step stress (Voigt), Pa.
  Matrix6d tangent(const Eigen::Matrix3d& C, const State& s, double dt) const;
  /// Algorithmic energy whose gradient is the step stress (for verification), Pa.
  double algorithmicEnergy(const Eigen::Matrix3d& C, const State& s, double dt) const;
  /// Commits the step: advances the internal variables to the state at C.
  void advance(const Eigen::Matrix3d& C, State& s, double dt) const;

 private:
  double gammaBar(double dt) const;
  Eigen::Matrix3d history(const State& s, double dt) const;  // Q
};

}  // namespace brainshift
