#include "fem/relaxation_error_bound.h"

#include <algorithm>
#include <cmath>

namespace brainshift {

HeavyBall heavyBall(double lmax, double lmin, double dtScale) {
  const double a = std::sqrt(lmax), b = std::sqrt(lmin);
  return {4.0 / ((a + b) * (a + b)) * dtScale * dtScale, ((a - b) / (a + b)) * ((a - b) / (a + b))};
}

double modeRate(const HeavyBall& hb, double lambda) {
  const double t = 1 + hb.beta - hb.alpha * lambda, disc = t * t - 4 * hb.beta;
  if (disc <= 0) return std::sqrt(hb.beta);
  return 0.5 * (std::abs(t) + std::sqrt(disc));
}

bool LowestModeEstimate::add(double num, double den, double& quotient) {
  num_ += num;
  den_ += den;
  if (++steps_ < window_) return false;
  const bool usable = den_ > 0 && num_ > 0 && std::isfinite(num_ / den_);
  if (usable) quotient = num_ / den_;
  reset();
  return usable;
}

double ErrorBound::update(double maxDu, double modeRate, double safety, double tolerance) {
  const std::size_t ring = history_.size();
  history_[static_cast<std::size_t>(steps_) % ring] = maxDu;
  ++steps_;
  if (maxDu == 0) {
    err_ = 0;
  } else if (steps_ > window_) {
    const double old = history_[static_cast<std::size_t>(steps_) % ring];  // max|Δu| window steps ago
    const double rateObs = old > 0 ? std::pow(maxDu / old, 1.0 / window_) : 1.0;
    const double rate = std::max(rateObs, modeRate);
    err_ = rate < 1 ? rate / (1 - rate) * maxDu : INFINITY;
  }
  below_ = safety * err_ < tolerance ? below_ + 1 : 0;
  return err_;
}

void ErrorBound::reset() {
  std::fill(history_.begin(), history_.end(), 0.0);
  steps_ = 0;
  below_ = 0;
}

}  // namespace brainshift
