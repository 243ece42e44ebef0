#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "fem/relaxation_error_bound.h"

using namespace brainshift;

// The heavy-ball rate is the larger root modulus of z² − (1 + β − αλ) z + β: compare with the
// roots in complex arithmetic over the whole spectrum, both under- and over-damped modes.
TEST(RelaxationErrorBound, ModeRateIsTheLargerRootModulus) {
  const HeavyBall hb = heavyBall(1.0, 1e-3, 1.0);
  for (double lambda : {1e-5, 1e-4, 1e-3, 3e-3, 0.01, 0.1, 0.5, 0.9, 1.0}) {
    const double t = 1 + hb.beta - hb.alpha * lambda;
    const std::complex<double> disc = std::sqrt(std::complex<double>(t * t - 4 * hb.beta));
    const double expected = std::max(std::abs((t + disc) / 2.0), std::abs((t - disc) / 2.0));
    EXPECT_NEAR(modeRate(hb, lambda), expected, 1e-12) << "lambda " << lambda;
  }
  // Optimal damping: every mode in [λmin, λmax] decays at least as fast as √β.
  EXPECT_NEAR(modeRate(hb, 1e-3), std::sqrt(hb.beta), 1e-6);
  EXPECT_NEAR(modeRate(hb, 1.0), std::sqrt(hb.beta), 1e-6);
}

TEST(RelaxationErrorBound, HeavyBallCoefficientsInClosedForm) {
  const HeavyBall same = heavyBall(1.0, 1.0, 1.0);  // one mode: the step lands on it
  EXPECT_DOUBLE_EQ(same.alpha, 1.0);
  EXPECT_DOUBLE_EQ(same.beta, 0.0);
  const HeavyBall hb = heavyBall(4.0, 1.0, 0.5);  // √λ = 2, 1
  EXPECT_DOUBLE_EQ(hb.alpha, 4.0 / 9.0 * 0.25);
  EXPECT_DOUBLE_EQ(hb.beta, 1.0 / 9.0);
}

// The iteration Δu ← βΔu + α(b − K u) on a diagonal K decays, once the fast mode has gone,
// at modeRate of the slowest mode: the observed ratio of successive errors must match it.
TEST(RelaxationErrorBound, ObservedDecayMatchesModeRate) {
  const double k[2] = {1.0, 0.001};
  const HeavyBall hb = heavyBall(1.0, 0.004, 1.0);  // λmin overestimated: the slow mode is overdamped
  double u[2] = {0, 0}, du[2] = {0, 0};
  const double b[2] = {1.0, 0.001};  // solution u = 1
  double prev = 0, ratio = 0;
  for (int n = 0; n < 800; ++n) {
    for (int i = 0; i < 2; ++i) {
      du[i] = hb.beta * du[i] + hb.alpha * (b[i] - k[i] * u[i]);
      u[i] += du[i];
    }
    const double err = std::abs(1.0 - u[1]);
    if (prev > 0) ratio = err / prev;
    prev = err;
  }
  EXPECT_NEAR(ratio, modeRate(hb, 0.001), 1e-6);
  EXPECT_GT(modeRate(hb, 0.001), std::sqrt(hb.beta));  // slower than the modes inside [λmin, λmax]
}

// For increments c ρⁿ the remaining displacement is exactly ρ/(1−ρ) times the last one.
TEST(RelaxationErrorBound, BoundIsExactForAGeometricDecay) {
  const int window = 10;
  ErrorBound bound(window);
  const double rho = 0.9;
  double du = 1.0, remaining = 0;
  for (int n = 0; n < 40; ++n, du *= rho) {
    const double e = bound.update(du, 0.0, 1.0, 1e-6);
    if (n < window) {
      EXPECT_TRUE(std::isinf(e));  // not enough history yet
    }
    remaining = du * rho / (1 - rho);
  }
  EXPECT_NEAR(bound.value(), remaining, 1e-9 * remaining);
  // A slower mode's rate takes over when it is larger than the observed one.
  ErrorBound slow(window);
  du = 1.0;
  for (int n = 0; n < 20; ++n, du *= rho) slow.update(du, 0.99, 1.0, 1e-6);
  EXPECT_NEAR(slow.value(), du / rho * 0.99 / 0.01, 1e-9);
}

TEST(RelaxationErrorBound, CountsStepsBelowToleranceAndResets) {
  ErrorBound bound(1);
  bound.update(1.0, 0.0, 1.5, 1.0);     // no rate yet: +inf
  EXPECT_EQ(bound.stepsBelow(), 0);
  bound.update(0.1, 0.0, 1.5, 1.0);     // ρ = 0.1: bound 0.0111
  bound.update(0.01, 0.0, 1.5, 1.0);
  EXPECT_EQ(bound.stepsBelow(), 2);
  bound.update(0.009, 0.0, 1.5, 1e-4);  // ρ = 0.9: bound 0.081, above
  EXPECT_EQ(bound.stepsBelow(), 0);
  const double last = bound.value();
  bound.reset();
  EXPECT_EQ(bound.value(), last);  // kept for reports
  EXPECT_EQ(bound.update(1.0, 0.0, 1.0, 1.0), last);  // too little history since the reset: not re-estimated
  EXPECT_EQ(bound.update(0.0, 0.0, 1.0, 1.0), 0.0);          // no motion: no error
}

TEST(RelaxationErrorBound, LowestModeQuotientPerWindow) {
  LowestModeEstimate est(3);
  double q = -1;
  EXPECT_FALSE(est.add(1.0, 10.0, q));
  EXPECT_FALSE(est.add(2.0, 10.0, q));
  EXPECT_TRUE(est.add(3.0, 10.0, q));
  EXPECT_DOUBLE_EQ(q, 6.0 / 30.0);
  // A window whose quotient is not positive gives nothing and starts over.
  q = -1;
  EXPECT_FALSE(est.add(-1.0, 1.0, q));
  EXPECT_FALSE(est.add(0.0, 1.0, q));
  EXPECT_FALSE(est.add(0.5, 1.0, q));
  EXPECT_EQ(q, -1);
  EXPECT_FALSE(est.add(1.0, 1.0, q));
}
