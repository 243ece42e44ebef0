#include <gtest/gtest.h>

#include "core/error.h"
#include "fd_check.h"
#include "materials/linear_elastic.h"

using namespace brainshift;
using namespace brainshift::test;

TEST(LinearElastic, StressAndTangentAreEnergyDerivatives) {
  const LinearElastic m = LinearElastic::fromYoungPoisson(3000, 0.3);
  Eigen::Matrix3d eps;
  eps << 0.01, 0.002, -0.003, 0.002, -0.02, 0.004, -0.003, 0.004, 0.005;
  // σ = ∂W/∂ε; with fdStress's convention (2∂W/∂C, C = I + 2ε) this is fdStress in C = 2ε.
  const Eigen::Matrix3d Sfd = fdStress([&](const Eigen::Matrix3d& c) { return m.energy(0.5 * c); }, 2 * eps);
  EXPECT_LT(relErr(m.stress(eps), Sfd, 1000), 1e-8);
  const Matrix6d Tfd = fdTangent([&](const Eigen::Matrix3d& c) { return m.stress(0.5 * c); }, 2 * eps);
  EXPECT_LT(relErr(m.tangent(), Tfd, 1000), 1e-8);
}

TEST(LinearElastic, HotLoopPk1IsSigmaOfSmallStrain) {
  const LinearElastic m = LinearElastic::fromYoungPoisson(3000, 0.3);
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> F;
  F << 1.01, 0.02, 0.0, -0.01, 0.98, 0.03, 0.0, 0.01, 1.02;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> P;
  m.pk1(F.data(), P.data());
  const Eigen::Matrix3d Fc = F;
  const Eigen::Matrix3d eps = 0.5 * (Fc + Fc.transpose()) - Eigen::Matrix3d::Identity();
  EXPECT_LT(relErr(Eigen::Matrix3d(P), m.stress(eps), 100), 1e-13);
}

TEST(LinearElastic, RejectsBadParameters) {
  EXPECT_THROW(LinearElastic::fromYoungPoisson(3000, 0.5), InputError);
  EXPECT_THROW(LinearElastic::fromYoungPoisson(0, 0.3), InputError);
  EXPECT_THROW(LinearElastic(-5000, 1000), InputError);
}
