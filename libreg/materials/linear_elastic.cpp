#include "materials/linear_elastic.h"

#include "materials/parameter_check.h"

namespace brainshift {

LinearElastic::LinearElastic(double lambda_, double mu_) : lambda(lambda_), mu(mu_) {
  detail::requirePositive("linear elastic", "mu", mu);
  if (!(std::isfinite(lambda) && lambda + 2.0 * mu / 3.0 > 0))
    detail::badParameter("linear elastic", "lambda", lambda, "must give a positive bulk modulus lambda + 2 mu/3");
}

LinearElastic LinearElastic::fromYoungPoisson(double E, double nu) {
  detail::requirePositive("linear elastic", "E", E);
  detail::requirePoisson("linear elastic", nu);
  return LinearElastic(E * nu / ((1 + nu) * (1 - 2 * nu)), detail::shearModulus(E, nu));
}

double LinearElastic::energy(const Eigen::Matrix3d& eps) const {
  const double tr = eps.trace();
  return 0.5 * lambda * tr * tr + mu * (eps.array() * eps.array()).sum();
}

Eigen::Matrix3d LinearElastic::stress(const Eigen::Matrix3d& eps) const {
  return lambda * eps.trace() * Eigen::Matrix3d::Identity() + mu * (eps + eps.transpose());
}

Matrix6d LinearElastic::tangent() const {
  Matrix6d D = Matrix6d::Zero();
  D.topLeftCorner<3, 3>().setConstant(lambda);
  for (int i = 0; i < 3; ++i) D(i, i) += 2 * mu;
  for (int i = 3; i < 6; ++i) D(i, i) = mu;
  return D;
}

}  // namespace brainshift
