#include <gtest/gtest.h>

#include "core/error.h"
#include "fd_check.h"
#include "materials/neo_hookean.h"

using namespace brainshift;
using namespace brainshift::test;

TEST(NeoHookean, StressIsTwiceEnergyGradient) {
  const NeoHookean m(1000, 30000);
  for (const auto& [name, F] : testDeformations()) {
    const Eigen::Matrix3d C = F.transpose() * F;
    const Eigen::Matrix3d Sfd = fdStress([&](const Eigen::Matrix3d& c) { return m.energy(c); }, C);
    EXPECT_LT(relErr(m.stress(C), Sfd, 1000), 1e-7) << name;
  }
}

TEST(NeoHookean, TangentIsStressDerivative) {
  const NeoHookean m(1000, 30000);
  for (const auto& [name, F] : testDeformations()) {
    const Eigen::Matrix3d C = F.transpose() * F;
    const Matrix6d Tfd = fdTangent([&](const Eigen::Matrix3d& c) { return m.stress(c); }, C);
    EXPECT_LT(relErr(m.tangent(C), Tfd, 1000), 1e-7) << name;
  }
}

TEST(NeoHookean, ReferenceStateIsStressFreeWithLinearTangent) {
  const NeoHookean m(1000, 30000);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_LT(m.stress(I).norm(), 1e-10);
  EXPECT_NEAR(m.energy(I), 0.0, 1e-12);
  // ℂ(I) = λ I⊗I + 2μ 𝕀 with λ = κ − 2μ/3
  const Matrix6d T = m.tangent(I);
  EXPECT_NEAR(T(0, 0), 30000 + 4.0 / 3.0 * 1000, 1e-8);
  EXPECT_NEAR(T(0, 1), 30000 - 2.0 / 3.0 * 1000, 1e-8);
  EXPECT_NEAR(T(3, 3), 1000, 1e-8);
}

TEST(NeoHookean, HotLoopPk1MatchesFS) {
  const NeoHookean m(1000, 30000);
  for (const auto& [name, F] : testDeformations()) {
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> Fr = F;
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> P;
    m.pk1(Fr.data(), P.data());
    const Eigen::Matrix3d ref = F * m.stress(F.transpose() * F);
    EXPECT_LT(relErr(Eigen::Matrix3d(P), ref, 1000), 1e-12) << name;
  }
}

TEST(NeoHookean, RejectsBadParametersNamingThem) {
  auto expectNames = [](auto&& f, const std::string& what) {
    try {
      f();
      ADD_FAILURE() << "no InputError for " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expectNames([] { NeoHookean::fromYoungPoisson(3000, 0.5); }, "'nu'");
  expectNames([] { NeoHookean::fromYoungPoisson(3000, 0.7); }, "'nu'");
  expectNames([] { NeoHookean::fromYoungPoisson(0, 0.45); }, "'E'");
  expectNames([] { NeoHookean::fromYoungPoisson(-5, 0.45); }, "'E'");
  expectNames([] { NeoHookean(-1, 10); }, "'mu'");
  expectNames([] { NeoHookean(1, 0); }, "'kappa'");
}
