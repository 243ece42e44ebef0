#include <gtest/gtest.h>

#include "error_message.h"

#include "core/error.h"
#include "fd_check.h"
#include "materials/neo_hookean.h"
#include "materials/ogden.h"

using namespace brainshift;
using namespace brainshift::test;

namespace {
std::vector<Ogden> ogdens() {
  return {Ogden({{400, -4.7}}, 40000),                    // seed brain
          Ogden({{300, 2.0}, {100, -3.0}, {20, 6.5}}, 25000)};  // three terms
}
}  // namespace

TEST(Ogden, StressIsTwiceEnergyGradient) {
  for (const Ogden& m : ogdens())
    for (const auto& [name, F] : testDeformations()) {
      const Eigen::Matrix3d C = F.transpose() * F;
      const Eigen::Matrix3d Sfd = fdStress([&](const Eigen::Matrix3d& c) { return m.energy(c); }, C);
      EXPECT_LT(relErr(m.stress(C), Sfd, 400), 1e-7) << name << ", " << m.terms.size() << " terms";
    }
}

TEST(Ogden, TangentIsStressDerivativeIncludingEqualStretches) {
  for (const Ogden& m : ogdens())
    for (const auto& [name, F] : testDeformations()) {
      const Eigen::Matrix3d C = F.transpose() * F;
      const Matrix6d Tfd = fdTangent([&](const Eigen::Matrix3d& c) { return m.stress(c); }, C);
      const Matrix6d T = m.tangent(C);
      EXPECT_LT(relErr(T, Tfd, 400), 1e-6) << name << ", " << m.terms.size() << " terms";
      EXPECT_LT(relErr(T, Matrix6d(T.transpose()), 400), 1e-12) << "major symmetry, " << name;
      EXPECT_TRUE(T.allFinite()) << name;
    }
}

TEST(Ogden, AlphaTwoIsNeoHookean) {
  const Ogden o({{700, 2.0}}, 9000);
  const NeoHookean n(700, 9000);
  for (const auto& [name, F] : testDeformations()) {
    const Eigen::Matrix3d C = F.transpose() * F;
    EXPECT_NEAR(o.energy(C), n.energy(C), 1e-9 * 700) << name;
    EXPECT_LT(relErr(o.stress(C), n.stress(C), 700), 1e-12) << name;
    EXPECT_LT(relErr(o.tangent(C), n.tangent(C), 700), 1e-10) << name;
  }
}

TEST(Ogden, ReferenceTangentHasShearModulusSumMu) {
  const Ogden m({{300, 2.0}, {100, -3.0}}, 25000);
  const Matrix6d T = m.tangent(Eigen::Matrix3d::Identity());
  EXPECT_NEAR(T(3, 3), 400, 1e-9);
  EXPECT_NEAR(T(0, 0), 25000 + 4.0 / 3.0 * 400, 1e-8);
}

TEST(Ogden, RejectsZeroAlphaAndBadModuli) {
  const auto msg = [](auto&& f) { return test::inputErrorMessage(f); };
  EXPECT_NE(msg([] { Ogden({{400, 0.0}}, 1e4); }).find("'alpha[0]'"), std::string::npos);
  EXPECT_NE(msg([] { Ogden({{400, -4.7}, {10, 0.0}}, 1e4); }).find("'alpha[1]'"), std::string::npos);
  EXPECT_NE(msg([] { Ogden({{-400, -4.7}}, 1e4); }).find("'mu'"), std::string::npos);
  EXPECT_NE(msg([] { Ogden({}, 1e4); }).find("'terms'"), std::string::npos);
  EXPECT_NE(msg([] { Ogden({{400, -4.7}}, -1); }).find("'kappa'"), std::string::npos);
  EXPECT_NE(msg([] { Ogden::fromYoungPoisson(1200, -4.7, 0.5); }).find("'nu'"), std::string::npos);
  EXPECT_NE(msg([] { Ogden::fromYoungPoisson(-1200, -4.7, 0.45); }).find("'E'"), std::string::npos);
}
