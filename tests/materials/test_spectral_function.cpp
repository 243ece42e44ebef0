#include <gtest/gtest.h>

#include <cmath>

#include "materials/spectral_function.h"

using namespace brainshift;

TEST(SpectralFunction, PowerDividedDifferenceIsSmoothAtCoincidence) {
  for (double k : {-3.35, -1.0, 0.5, 2.0}) {
    const double y = 0.83;
    EXPECT_NEAR(powerDividedDifference(y, y, k), k * std::pow(y, k - 1), 1e-15);
    for (double h : {1e-3, 1e-6, 1e-9, 1e-12}) {
      const double x = y * (1 + h);
      const double exact = (std::pow(x, k) - std::pow(y, k)) / (x - y);  // fine for h ≥ 1e-6
      const double v = powerDividedDifference(x, y, k);
      if (h >= 1e-6) {
        EXPECT_NEAR(v / exact, 1.0, 1e-8) << k << " " << h;
      }
      EXPECT_NEAR(v, k * std::pow(y, k - 1), 2 * std::abs(k * (k - 1)) * h + 1e-14) << k << " " << h;
    }
  }
}

TEST(SpectralFunction, DecompositionReconstructsRepeatedEigenvalues) {
  Eigen::Matrix3d A = Eigen::Vector3d(2.0, 0.7, 0.7).asDiagonal();
  const Spectral s = spectralDecomposition(A);
  EXPECT_LT((s.n * s.c.asDiagonal() * s.n.transpose() - A).norm(), 1e-14);
}
