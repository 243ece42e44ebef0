// Moving-least-squares smoothing of values sampled on a surface.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mesh/surface_smoothing.h"

using namespace brainshift;

namespace {
// Jittered samples of a spherical cap (radius 60 mm, 40 mm across) at `spacing` mm.
Eigen::Matrix3Xd capPoints(double spacing, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.3 * spacing, 0.3 * spacing);
  std::vector<Eigen::Vector3d> p;
  for (double a = -20; a <= 20; a += spacing)
    for (double b = -20; b <= 20; b += spacing) {
      const double x = a + jitter(rng), y = b + jitter(rng);
      p.emplace_back(x, y, std::sqrt(60.0 * 60.0 - x * x - y * y));
    }
  Eigen::Matrix3Xd X(3, static_cast<Eigen::Index>(p.size()));
  for (std::size_t k = 0; k < p.size(); ++k) X.col(static_cast<Eigen::Index>(k)) = p[k];
  return X;
}

Eigen::Matrix3Xd affineField(const Eigen::Matrix3Xd& X) {
  Eigen::Matrix3d G;
  G << 0.10, -0.05, 0.02, 0.03, 0.08, -0.04, -0.06, 0.01, 0.12;
  return (G * X).colwise() + Eigen::Vector3d(1.5, -2.0, 4.0);
}
}  // namespace

TEST(MovingLeastSquares, ReproducesAnAffineFieldOnACurvedSurfaceIncludingItsRim) {
  const Eigen::Matrix3Xd X = capPoints(1.0, 1);
  const Eigen::Matrix3Xd u = affineField(X);
  const Eigen::Matrix3Xd s = movingLeastSquares(X, u, 2.0);
  // Every point, rim points included (one-sided neighbourhoods): a Gaussian average would be
  // off there by ~|G| σ ≈ 0.2 mm.
  EXPECT_LT((s - u).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(MovingLeastSquares, AveragesOutNoiseBelowSigmaAndLeavesSparseSamplesAlone) {
  const Eigen::Matrix3Xd X = capPoints(1.0, 2);
  const Eigen::Matrix3Xd truth = affineField(X);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  Eigen::Matrix3Xd u = truth;
  for (Eigen::Index k = 0; k < u.size(); ++k) u.data()[k] += noise(rng);
  const Eigen::Matrix3Xd s = movingLeastSquares(X, u, 2.0);
  const double before = std::sqrt((u - truth).squaredNorm() / static_cast<double>(u.cols()));
  const double after = std::sqrt((s - truth).squaredNorm() / static_cast<double>(u.cols()));
  // ~25 effective neighbours, 3 fitted parameters per component: the RMS error drops ≥ 3×.
  EXPECT_LT(after, before / 3) << before << " → " << after;

  // Samples 10 σ apart have no neighbour within 3σ: unchanged, as is σ = 0.
  const Eigen::Matrix3Xd Xs = capPoints(10.0, 4);
  Eigen::Matrix3Xd us = affineField(Xs);
  for (Eigen::Index k = 0; k < us.size(); ++k) us.data()[k] += noise(rng);
  EXPECT_EQ(movingLeastSquares(Xs, us, 1.0), us);
  EXPECT_EQ(movingLeastSquares(X, u, 0.0), u);
}
