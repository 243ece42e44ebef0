#include "materials/isochoric_split.h"

#include <Eigen/LU>
#include <cmath>

namespace brainshift {

SplitKinematics splitKinematics(const Eigen::Matrix3d& C) {
  SplitKinematics k;
  k.C = C;
  k.Cinv = C.inverse();
  k.J = std::sqrt(C.determinant());
  k.Jm23 = 1.0 / std::cbrt(k.J * k.J);
  k.Cbar = k.Jm23 * C;
  return k;
}

Eigen::Matrix3d isochoricStress(const SplitKinematics& k, const Eigen::Matrix3d& Sbar) {
  const double SC = (Sbar.array() * k.C.array()).sum();  // S̄ : C
  return k.Jm23 * (Sbar - (SC / 3.0) * k.Cinv);
}

Eigen::Matrix3d splitStress(const SplitKinematics& k, const Eigen::Matrix3d& Sbar, double kappa) {
  return isochoricStress(k, Sbar) + volumetricStress(k, kappa);
}

Matrix6d isochoricTangent(const SplitKinematics& k, const Eigen::Matrix3d& Sbar, const Matrix6d& CCbar,
                          const Eigen::Matrix3d& Siso) {
  const Eigen::DiagonalMatrix<double, 6> W(voigtWeights());
  const Matrix6d P = symIdentity() - dyad(k.Cinv, k.C) / 3.0;                  // ℙ
  const Matrix6d Ptilde = symSquare(k.Cinv) - dyad(k.Cinv, k.Cinv) / 3.0;      // ℙ̃
  const double trSbar = k.Jm23 * (Sbar.array() * k.C.array()).sum();           // Tr(J^(−2/3) S̄)
  const Matrix6d PCP = P * W * (k.Jm23 * k.Jm23 * CCbar) * W * P.transpose();  // ℙ : ℂ̄ : ℙᵀ
  return PCP + (2.0 / 3.0) * trSbar * Ptilde -
         (2.0 / 3.0) * (dyad(k.Cinv, Siso) + dyad(Siso, k.Cinv));
}

Matrix6d volumetricTangent(const SplitKinematics& k, double kappa) {
  const double p = kappa * (k.J - 1);
  const double ptilde = p + k.J * kappa;
  return k.J * ptilde * dyad(k.Cinv, k.Cinv) - 2.0 * k.J * p * symSquare(k.Cinv);
}

}  // namespace brainshift
