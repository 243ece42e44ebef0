#include <gtest/gtest.h>

#include <cmath>

#include "materials/fast_math.h"

using brainshift::invCbrt;

TEST(FastMath, InverseCubeRootIsAccurateOverManyDecades) {
  double worst = 0;
  for (int e = -3000; e <= 3000; ++e) {
    const double x = std::pow(10.0, e / 100.0) * (1 + 0.37 * std::sin(e));
    worst = std::max(worst, std::abs(invCbrt(x) * std::cbrt(x) - 1));
  }
  EXPECT_LT(worst, 1e-15);  // a few ulp
  EXPECT_DOUBLE_EQ(invCbrt(1.0), 1.0);
  EXPECT_NEAR(invCbrt(8.0), 0.5, 3e-16);
}
