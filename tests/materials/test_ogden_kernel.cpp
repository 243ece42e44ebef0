#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "fd_check.h"
#include "materials/ogden.h"
#include "materials/ogden_kernel.h"

using namespace brainshift;
using namespace brainshift::test;

namespace {
using RowMajor = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Eigen::Matrix3d hotPk1(const Ogden& m, const Eigen::Matrix3d& F) {
  const RowMajor Fr = F;
  RowMajor P;
  m.pk1(Fr.data(), P.data());
  return P;
}

Eigen::Matrix3d spectralPk1(const Ogden& m, const Eigen::Matrix3d& F) {
  return F * m.stress(F.transpose() * F);
}

Eigen::Matrix3d rotation(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// The states the brief of the fast path names: F = I, equal principal stretches (all three,
// two, nearly two), uniaxial 0.6–1.4, the shared test deformations, random F with J ∈ [0.5, 1.5].
std::vector<std::pair<std::string, Eigen::Matrix3d>> probeStates() {
  std::vector<std::pair<std::string, Eigen::Matrix3d>> out;
  for (const auto& [name, F] : testDeformations()) out.emplace_back(name, F);
  const Eigen::Matrix3d R = rotation(0.9, {1, -2, 0.5}), Q = rotation(-0.4, {0.3, 1, 1});
  for (double l : {0.8, 1.0, 1.25}) out.emplace_back("equal stretches " + std::to_string(l), l * R);
  for (double l = 0.6; l <= 1.4001; l += 0.05) {
    const double q = 1 / std::sqrt(l);
    out.emplace_back("uniaxial " + std::to_string(l), Eigen::Vector3d(l, q, q).asDiagonal().toDenseMatrix());
    out.emplace_back("rotated uniaxial " + std::to_string(l), R * Eigen::Vector3d(q, l, q).asDiagonal() * Q);
  }
  for (double gap : {1e-3, 1e-6, 1e-9, 1e-12})
    out.emplace_back("two stretches " + std::to_string(gap) + " apart",
                     R * Eigen::Vector3d(0.85, 1.1, 1.1 + gap).asDiagonal() * Q);
  out.emplace_back("small strain", Eigen::Matrix3d::Identity() + 1e-4 * Q);
  // inverted (det F < 0): both paths give the mirror image's stress (J = √det C)
  out.emplace_back("inverted", R * Eigen::Vector3d(-0.3, 1.1, 1.2).asDiagonal() * Q);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-0.35, 0.35);
  while (out.size() < 400) {
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    for (int i = 0; i < 9; ++i) F.data()[i] += U(rng);
    const double J = F.determinant();
    if (J >= 0.5 && J <= 1.5) out.emplace_back("random J = " + std::to_string(J), F);
  }
  return out;
}

std::vector<Ogden> models() {
  return {Ogden({{400, -4.7}}, 40000),                  // seed brain
          Ogden::fromYoungPoisson(1200, -4.7, 0.49),     // nearly incompressible
          Ogden({{700, 2.0}}, 9000),                     // neo-Hookean
          Ogden({{250, 6.5}}, 20000),                    // positive α
          Ogden({{300, 2.0}, {100, -3.0}}, 25000),       // two terms
          Ogden({{842 * 0.185, -4.7}, {50, 9.0}}, 5e4),  // two terms, mixed signs of k
          Ogden({{300, 2.0}, {100, -3.0}, {20, 6.5}}, 25000)};  // three terms: spectral path
}
}  // namespace

TEST(OgdenKernel, LogAndExpMatchLibm) {
  for (double x = 1e-6; x < 1e6; x *= 1.0137)
    EXPECT_NEAR(ogden_kernel::logPositive(x), std::log(x), 1e-15 * std::max(1.0, std::abs(std::log(x)))) << x;
  for (double x = -40; x < 40; x += 0.0173) {
    double e, em1;
    ogden_kernel::expExpm1(x, e, em1);
    EXPECT_NEAR(e, std::exp(x), 1e-15 * std::exp(x)) << x;
    EXPECT_NEAR(em1, std::expm1(x), 1e-15 * std::abs(std::expm1(x))) << x;
  }
  for (double x : {1e-300, 1e-17, -1e-12, 3e-9, 0.0}) {
    double e, em1;
    ogden_kernel::expExpm1(x, e, em1);
    EXPECT_DOUBLE_EQ(em1, std::expm1(x)) << x;  // full relative accuracy for tiny arguments
  }
}

TEST(OgdenKernel, HotLoopPk1MatchesSpectralFS) {
  const auto states = probeStates();
  for (const Ogden& m : models())
    for (const auto& [name, F] : states) {
      const Eigen::Matrix3d P = hotPk1(m, F), Pref = spectralPk1(m, F);
      EXPECT_LT(relErr(P, Pref, m.shearModulus() * 1e-3), 1e-9) << name << ", " << m.terms.size() << " terms, alpha "
                                                                << m.terms[0].alpha;
    }
}

TEST(OgdenKernel, ReferenceStateIsStressFreeAndEqualStretchesArePurePressure) {
  const Ogden m({{400, -4.7}}, 40000);
  EXPECT_LT(hotPk1(m, Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  // F = λ R: S̄ ∝ I, DEV removes it, P = J κ (J − 1) F⁻ᵀ exactly.
  const Eigen::Matrix3d F = 1.1 * rotation(0.3, {1, 1, 0});
  const double J = F.determinant();
  const Eigen::Matrix3d Pvol = J * m.kappa * (J - 1) * F.inverse().transpose();
  EXPECT_LT(relErr(hotPk1(m, F), Pvol, 1.0), 1e-12);
}

TEST(OgdenKernel, HotLoopPk1IsObjective) {
  const Eigen::Matrix3d Q = rotation(2.1, {0.3, -1, 0.4});
  for (const Ogden& m : models())
    for (const auto& [name, F] : testDeformations())
      EXPECT_LT(relErr(hotPk1(m, Q * F), Eigen::Matrix3d(Q * hotPk1(m, F)), m.shearModulus()), 1e-12) << name;
}
