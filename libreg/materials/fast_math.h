#pragma once
// Branch-free scalar helpers that GCC/Clang vectorise inside `#pragma omp simd` loops
// (no libm calls, which would block vectorisation without -ffast-math).
#include <cstdint>
#include <cstring>

/// Forces inlining of the small hot-loop functions into vectorised element loops.
#if defined(__GNUC__)
#define BRAINSHIFT_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define BRAINSHIFT_ALWAYS_INLINE inline
#endif

namespace brainshift {

/// x^(−1/3) for x > 0 (any magnitude a double can hold), accurate to ~1 ulp.
/// Bit-level initial guess (≤ 4 % error) refined by four Newton steps y ← y (4 − x y³)/3,
/// whose error contracts as e ← 2e² (4 % → 3e-3 → 2e-5 → 7e-10 → 1e-18).
BRAINSHIFT_ALWAYS_INLINE double invCbrt(double x) {
  std::int64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  // log2 of the float bit pattern is ≈ linear: y ≈ x^(−1/3) ⇔ bits(y) ≈ (4/3)·B − bits(x)/3.
  const double guess = 6142639395932057600.0 - static_cast<double>(bits) / 3.0;
  const std::int64_t ybits = static_cast<std::int64_t>(guess);
  double y;
  std::memcpy(&y, &ybits, sizeof y);
#pragma GCC unroll 4
  for (int it = 0; it < 4; ++it) y = y * (4.0 - x * y * y * y) * (1.0 / 3.0);
  return y;
}

}  // namespace brainshift
