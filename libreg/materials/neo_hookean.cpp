#include "materials/neo_hookean.h"

#include "materials/isochoric_split.h"
#include "materials/parameter_check.h"

namespace brainshift {

NeoHookean::NeoHookean(double mu_, double kappa_) : mu(mu_), kappa(kappa_) {
  detail::requirePositive("neo-Hookean", "mu", mu);
  detail::requirePositive("neo-Hookean", "kappa", kappa);
}

NeoHookean NeoHookean::fromYoungPoisson(double E, double nu) {
  detail::requirePositive("neo-Hookean", "E", E);
  detail::requirePoisson("neo-Hookean", nu);
  return NeoHookean(detail::shearModulus(E, nu), detail::bulkModulus(E, nu));
}

double NeoHookean::energy(const Eigen::Matrix3d& C) const {
  const SplitKinematics k = splitKinematics(C);
  return 0.5 * mu * (k.Cbar.trace() - 3.0) + volumetricEnergy(k.J, kappa);
}

Eigen::Matrix3d NeoHookean::stress(const Eigen::Matrix3d& C) const {
  const SplitKinematics k = splitKinematics(C);
  return splitStress(k, mu * Eigen::Matrix3d::Identity(), kappa);
}

Matrix6d NeoHookean::tangent(const Eigen::Matrix3d& C) const {
  const SplitKinematics k = splitKinematics(C);
  const Eigen::Matrix3d Sbar = mu * Eigen::Matrix3d::Identity();
  return isochoricTangent(k, Sbar, Matrix6d::Zero(), isochoricStress(k, Sbar)) + volumetricTangent(k, kappa);
}

}  // namespace brainshift
