#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "fd_check.h"
#include "core/error.h"
#include "materials/material.h"

using namespace brainshift;
using namespace brainshift::test;

namespace {
std::vector<Material> allMaterials() {
  return {LinearElastic::fromYoungPoisson(3000, 0.45), NeoHookean::fromYoungPoisson(3000, 0.45),
          Bimodular::fromYoungPoisson(1800, 900, 0.45), Ogden::fromYoungPoisson(1200, -4.7, 0.45),
          OgdenViscoelastic::seedBrain(0.45)};
}
template <class M>
Eigen::Matrix3d hotPk1(const M& m, const Eigen::Matrix3d& F) {
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> Fr = F;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> P;
  m.pk1(Fr.data(), P.data());
  return P;
}
}  // namespace

// Objectivity: P(Q F) = Q P(F) for every rotation Q (finite-strain models only).
TEST(Material, FiniteStrainModelsAreObjective) {
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -1, 0.4).normalized()).toRotationMatrix();
  for (const Material& m : allMaterials()) {
    for (const auto& [name, F] : testDeformations()) {
      const Eigen::Matrix3d P = firstPiola(m, F), PQ = firstPiola(m, Q * F);
      if (isSmallStrain(m)) continue;
      EXPECT_LT(relErr(PQ, Eigen::Matrix3d(Q * P), 100), 1e-12) << materialName(m) << ", " << name;
    }
  }
  for (const auto& [name, F] : testDeformations()) {
    const NeoHookean nh = NeoHookean::fromYoungPoisson(3000, 0.45);
    const Bimodular bm = Bimodular::fromYoungPoisson(1800, 900, 0.45);
    EXPECT_LT(relErr(hotPk1(nh, Q * F), Eigen::Matrix3d(Q * hotPk1(nh, F)), 100), 1e-12) << name;
    EXPECT_LT(relErr(hotPk1(bm, Q * F), Eigen::Matrix3d(Q * hotPk1(bm, F)), 100), 1e-12) << name;
  }
}

// A rigid 90° rotation is stress free for every finite-strain model; linear elasticity
// reports σ = −2(λ + μ) on the rotation plane.
TEST(Material, RigidRotationIsStressFreeExceptLinearElastic) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const Material& m : allMaterials()) {
    const double Pmax = firstPiola(m, R).cwiseAbs().maxCoeff();
    if (isSmallStrain(m)) {
      const auto& le = std::get<LinearElastic>(m);
      EXPECT_NEAR(Pmax, 2 * (le.lambda + le.mu), 1e-6) << materialName(m);
    } else {
      EXPECT_LT(Pmax, 1e-9) << materialName(m);
    }
  }
}

TEST(Material, SmallStrainModuliMatchReferenceTangent) {
  for (const Material& m : allMaterials()) {
    const SmallStrainModuli k = smallStrainModuli(m);
    EXPECT_GT(k.mu, 0) << materialName(m);
    EXPECT_GT(k.pWave(), k.mu) << materialName(m);
  }
  const auto k = smallStrainModuli(NeoHookean(1000, 30000));
  EXPECT_NEAR(k.pWave(), 30000 + 4000.0 / 3, 1e-9);
}

// scaledStiffness(m, k) is the same law k times stiffer: P_k(F) = k P(F) at every F (so ν,
// exponents and the stress-strain shape are kept), and the small-strain moduli scale by k.
TEST(Material, ScaledStiffnessScalesTheStressAtEveryDeformation) {
  for (const Material& m : allMaterials()) {
    const Material m3 = scaledStiffness(m, 3.0);
    EXPECT_EQ(m3.index(), m.index()) << materialName(m);
    for (const auto& [name, F] : testDeformations())
      EXPECT_LT(relErr(firstPiola(m3, F), Eigen::Matrix3d(3.0 * firstPiola(m, F)), 100), 1e-12)
          << materialName(m) << ", " << name;
    EXPECT_NEAR(smallStrainModuli(m3).mu, 3.0 * smallStrainModuli(m).mu, 1e-9 * smallStrainModuli(m).mu);
    EXPECT_NEAR(smallStrainModuli(m3).lambda, 3.0 * smallStrainModuli(m).lambda, 1e-9 * std::abs(smallStrainModuli(m).lambda));
  }
  // Two terms, one with a negative μ; and a relaxation spectrum unlike the default one.
  const Material two = Ogden({{500.0, -4.7}, {-80.0, 2.0}}, 30000.0);
  for (const auto& [name, F] : testDeformations())
    EXPECT_LT(relErr(firstPiola(scaledStiffness(two, 2.5), F), Eigen::Matrix3d(2.5 * firstPiola(two, F)), 100), 1e-12)
        << "two-term Ogden, " << name;
  const OgdenViscoelastic ve(Ogden({{842.0, -4.7}}, 40000.0), {{0.2, 3.0}, {0.1, 30.0}, {0.3, 300.0}});
  const Material scaled = scaledStiffness(ve, 3.0);
  const auto& ve3 = std::get<OgdenViscoelastic>(scaled);
  ASSERT_EQ(ve3.prony.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(ve3.prony[i].g, ve.prony[i].g);
    EXPECT_EQ(ve3.prony[i].tau, ve.prony[i].tau);
  }
  EXPECT_NEAR(ve3.elastic.kappa, 3 * 40000.0, 1e-6);
  for (double k : {0.0, -1.0, std::nan(""), HUGE_VAL})
    EXPECT_THROW(scaledStiffness(allMaterials()[0], k), InputError) << k;
}
