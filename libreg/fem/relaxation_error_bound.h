#pragma once
// The damped iteration of dynamic relaxation and its stopping rule: heavy-ball coefficients
// from the extreme eigenvalues of M⁻¹K, the lowest-eigenvalue estimate from the iterates, and
// the bound on the remaining displacement error.
#include <limits>
#include <vector>

namespace brainshift {

/// Coefficients of Δu^(n+1) = β Δu^n + α M⁻¹ r^n (central differences with damping c:
/// α = 2Δt²/(2+cΔt), β = (2−cΔt)/(2+cΔt); optimal c = 2ω_min).
struct HeavyBall {
  double alpha = 0, beta = 0;
};
/// α = 4/(√λmax + √λmin)² · dtScale², β = ((√λmax − √λmin)/(√λmax + √λmin))².
HeavyBall heavyBall(double lmax, double lmin, double dtScale);
/// Spectral radius of the heavy-ball step on a mode of eigenvalue λ: the larger root modulus
/// of z² − (1 + β − αλ) z + β = 0 (√β when the roots are complex).
double modeRate(const HeavyBall& hb, double lambda);

/// Rayleigh quotient λmin ≈ Σ Δuᵀ(f^n − f^(n−1)) / Σ ΔuᵀMΔu over windows of steps.
class LowestModeEstimate {
 public:
  explicit LowestModeEstimate(int window) : window_(window) {}
  /// Adds one step's numerator and denominator; at the end of a window, true with the
  /// window's quotient in `quotient` when it is positive and finite (and starts a new window).
  bool add(double num, double den, double& quotient);
  void reset() { num_ = den_ = 0, steps_ = 0; }

 private:
  int window_;
  double num_ = 0, den_ = 0;
  int steps_ = 0;
};

/// Bound on the remaining displacement error, ρ/(1−ρ)·max|Δu| (mm), with ρ the larger of the
/// decay rate of max|Δu| observed over `window` steps and a given mode's rate, and the count
/// of consecutive steps it stayed below a tolerance.
class ErrorBound {
 public:
  explicit ErrorBound(int window) : window_(window), history_(static_cast<std::size_t>(window) + 1, 0.0) {}
  /// One relaxation step with increment maxDu and the slowest mode's rate under the damping in
  /// use; counts the step as below when safety · bound < tolerance. Returns the bound (+inf
  /// until `window` steps are known or while ρ ≥ 1; 0 when maxDu = 0).
  double update(double maxDu, double modeRate, double safety, double tolerance);
  double value() const { return err_; }         ///< the last bound (+inf before the first)
  int stepsBelow() const { return below_; }     ///< consecutive steps below the tolerance
  void resetBelow() { below_ = 0; }
  /// Forgets the increments and the count (the bound's last value is kept, for reports).
  void reset();

 private:
  int window_;
  std::vector<double> history_;  // max|Δu| of the last window + 1 steps (ring buffer)
  long steps_ = 0;
  double err_ = std::numeric_limits<double>::infinity();
  int below_ = 0;
};

}  // namespace brainshift
