#include <gtest/gtest.h>

#include <Eigen/LU>

#include "pipeline/result_fields.h"

using namespace brainshift;

namespace {
TetMesh oneTet() {
  TetMesh m;
  m.X.resize(3, 4);
  m.X << 0, 2, 0, 0.3,
         0, 0, 1.5, 0.2,
         0, 0, 0, 1.1;
  m.tets.resize(4, 1);
  m.tets.col(0) << 0, 1, 2, 3;
  m.labels.setConstant(1, 1);
  return m;
}
}  // namespace

TEST(ResultFields, AffineStretchGivesExactJAndGreenStrain) {
  const TetMesh m = oneTet();
  Eigen::Matrix3d F;
  F << 1.2, 0.1, 0, 0, 0.9, 0, 0, 0, 1.05;
  const Eigen::Matrix3Xd u = (F - Eigen::Matrix3d::Identity()) * m.X;
  const NeoHookean nh = NeoHookean::fromYoungPoisson(3000, 0.45);
  const auto r = computeTetFields(m, u, {{{1}, nh, 1000}});
  EXPECT_NEAR(r.J[0], F.determinant(), 1e-12);
  const Eigen::Matrix3d E = 0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity());
  EXPECT_NEAR(r.green(0, 0), E(0, 0), 1e-12);
  EXPECT_NEAR(r.green(3, 0), E(0, 1), 1e-12);  // XY slot
  EXPECT_NEAR(r.green(2, 0), E(2, 2), 1e-12);
}

TEST(ResultFields, PureDilationOfNeoHookeanGivesHydrostaticCauchyStress) {
  // F = s I: b̄ = I so the deviatoric stress vanishes and σ = κ (J − 1) I.
  const TetMesh m = oneTet();
  const double s = 1.03, J = s * s * s;
  const Eigen::Matrix3Xd u = (s - 1) * m.X;
  const NeoHookean nh(500.0, 20000.0);
  const auto r = computeTetFields(m, u, {{{1}, nh, 1000}});
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.cauchy(c, 0), 20000.0 * (J - 1), 1e-8);
  for (int c = 3; c < 6; ++c) EXPECT_NEAR(r.cauchy(c, 0), 0.0, 1e-9);
}

TEST(ResultFields, RigidRotationIsStressFree) {
  const TetMesh m = oneTet();
  Eigen::Matrix3d R;
  R << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // 90° about z
  const Eigen::Matrix3Xd u = (R - Eigen::Matrix3d::Identity()) * m.X;
  const auto r = computeTetFields(m, u, {{{1}, Bimodular{}, 1000}});
  EXPECT_NEAR(r.J[0], 1.0, 1e-12);
  EXPECT_LT(r.green.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(r.cauchy.cwiseAbs().maxCoeff(), 1e-8);
}
