#pragma once
// The decoupled (isochoric/volumetric) form shared by the hyperelastic brain materials:
//
//   W(C) = W̄(C̄) + U(J),   J = √det C,  C̄ = J^(−2/3) C,  U(J) = κ/2 (J − 1)².
//
// A material supplies only its isochoric part as a function of an unconstrained
// symmetric C̄: the energy W̄, the fictitious stress S̄ = 2 ∂W̄/∂C̄ and the fictitious
// tangent ℂ̄ = 4 ∂²W̄/∂C̄∂C̄. The functions below push them through the kinematics of the
// split (Holzapfel, Nonlinear Solid Mechanics, 2000, §6.4–6.6):
//
//   S_iso = J^(−2/3) DEV S̄,            DEV(·) = (·) − ⅓ [(·):C] C⁻¹
//   S_vol = J p C⁻¹,                    p = U′(J) = κ (J − 1)
//   ℂ_iso = ℙ : (J^(−4/3) ℂ̄) : ℙᵀ + ⅔ (J^(−2/3) S̄ : C) ℙ̃ − ⅔ (C⁻¹ ⊗ S_iso + S_iso ⊗ C⁻¹)
//   ℂ_vol = J p̃ C⁻¹ ⊗ C⁻¹ − 2 J p C⁻¹ ⊙ C⁻¹,   p̃ = p + J U″(J)
//   ℙ = 𝕀 − ⅓ C⁻¹ ⊗ C,   ℙ̃ = C⁻¹ ⊙ C⁻¹ − ⅓ C⁻¹ ⊗ C⁻¹.
#include <Eigen/Core>

#include "materials/voigt.h"

namespace brainshift {

/// Kinematic quantities of the split at one right Cauchy–Green tensor C (SPD).
struct SplitKinematics {
  Eigen::Matrix3d C;     ///< right Cauchy–Green tensor
  Eigen::Matrix3d Cinv;  ///< C⁻¹
  double J;              ///< √det C
  double Jm23;           ///< J^(−2/3)
  Eigen::Matrix3d Cbar;  ///< isochoric C̄ = J^(−2/3) C (det C̄ = 1)
};

/// Evaluates the split kinematics of C (precondition: C symmetric positive definite).
SplitKinematics splitKinematics(const Eigen::Matrix3d& C);

/// Volumetric energy U(J) = κ/2 (J − 1)², Pa.
inline double volumetricEnergy(double J, double kappa) { return 0.5 * kappa * (J - 1) * (J - 1); }

/// S = J^(−2/3) DEV S̄ + J κ (J − 1) C⁻¹ (S̄ = fictitious stress of the isochoric part).
Eigen::Matrix3d splitStress(const SplitKinematics& k, const Eigen::Matrix3d& Sbar, double kappa);

/// Isochoric part only: S_iso = J^(−2/3) DEV S̄.
Eigen::Matrix3d isochoricStress(const SplitKinematics& k, const Eigen::Matrix3d& Sbar);

/// Isochoric tangent ℂ_iso from S̄, ℂ̄ = 4∂²W̄/∂C̄∂C̄ and S_iso (formula in the file comment).
Matrix6d isochoricTangent(const SplitKinematics& k, const Eigen::Matrix3d& Sbar, const Matrix6d& CCbar,
                          const Eigen::Matrix3d& Siso);

/// Volumetric tangent ℂ_vol of U(J) = κ/2 (J − 1)².
Matrix6d volumetricTangent(const SplitKinematics& k, double kappa);

/// Volumetric stress S_vol = J κ (J − 1) C⁻¹.
inline Eigen::Matrix3d volumetricStress(const SplitKinematics& k, double kappa) {
  return k.J * kappa * (k.J - 1) * k.Cinv;
}

}  // namespace brainshift
