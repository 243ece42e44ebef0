#pragma once
// Hot-loop first Piola–Kirchhoff stress of an Ogden solid with a fixed number of terms:
// closed-form eigenvalues of C̄, the matrix function S̄ = g(C̄) as a quadratic in dev C̄
// (no eigenvectors), libm-free ln/exp. Branch-free, so GCC vectorises element loops over it.
#include <cstdint>
#include <cstring>

#include "materials/fast_math.h"

namespace brainshift::ogden_kernel {

BRAINSHIFT_ALWAYS_INLINE std::uint64_t bitsOf(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
BRAINSHIFT_ALWAYS_INLINE double fromBits(std::uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

/// 1.5·2⁵²: for |n| < 2⁵¹, (x + kShift) rounds x to the integer n held in its low mantissa
/// bits (bits(x + kShift) = bits(kShift) + n), so ints ↔ doubles need no conversion instructions.
constexpr double kShift = 6755399441055744.0;
constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2, high part (n·kLn2Hi exact for |n| < 2²¹)
constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 − kLn2Hi

/// ln x for finite normal x > 0, ~2 ulp. x = 2ᵉ m, m ∈ [√½, √2):
///   ln x = e ln 2 + 2 atanh u,   u = (m − 1)/(m + 1), |u| ≤ 0.172,   2 atanh u = 2u Σ_{j≤10} u²ʲ/(2j + 1).
BRAINSHIFT_ALWAYS_INLINE double logPositive(double x) {
  constexpr std::uint64_t kSqrtHalf = 0x3FE6A09E667F3BCDull, kMantissa = 0x000FFFFFFFFFFFFFull;
  const std::uint64_t t = bitsOf(x) - kSqrtHalf;
  const double m = fromBits(kSqrtHalf + (t & kMantissa));
  const double e = fromBits(bitsOf(kShift) + static_cast<std::uint64_t>(static_cast<std::int64_t>(t) >> 52)) - kShift;
  const double u = (m - 1.0) / (m + 1.0), z = u * u;
  double s = 1.0 / 21.0;
#pragma GCC unroll 10
  for (int j = 9; j >= 0; --j) s = s * z + 1.0 / (2 * j + 1);
  return e * kLn2Hi + (e * kLn2Lo + 2.0 * u * s);
}

/// eˣ and eˣ − 1, both to ~2 ulp relative (also eˣ − 1 for tiny x); x is clamped to [−700, 700].
/// x = n ln 2 + t, |t| ≤ ½ ln 2:  eˣ − 1 = 2ⁿ q + (2ⁿ − 1),  eˣ = 2ⁿ (1 + q),  q = eᵗ − 1 by
/// its Taylor series to t¹³ (remainder < 2e-17 relative).
BRAINSHIFT_ALWAYS_INLINE void expExpm1(double x, double& ex, double& em1) {
  constexpr double kLog2e = 1.4426950408889634;
  x = x < -700.0 ? -700.0 : (x > 700.0 ? 700.0 : x);
  const double shifted = x * kLog2e + kShift;
  const double n = shifted - kShift;
  const double t = (x - n * kLn2Hi) - n * kLn2Lo;
  // 1/13!, 1/12!, …, 1/2!
  constexpr double kInvFact[12] = {1.0 / 6227020800.0, 1.0 / 479001600.0, 1.0 / 39916800.0, 1.0 / 3628800.0,
                                   1.0 / 362880.0,     1.0 / 40320.0,     1.0 / 5040.0,     1.0 / 720.0,
                                   1.0 / 120.0,        1.0 / 24.0,        1.0 / 6.0,        0.5};
  double p = kInvFact[0];
#pragma GCC unroll 11
  for (int j = 1; j < 12; ++j) p = p * t + kInvFact[j];
  const double q = t + t * t * p;
  const double s = fromBits((bitsOf(shifted) - bitsOf(kShift) + 1023) << 52);  // 2ⁿ
  ex = s + s * q;
  em1 = s * q + (s - 1.0);
}

/// J₂ = ½ D:D of D = dev C̄ below which D is treated as zero (confluent divided differences).
constexpr double kIsotropicJ2 = 1e-40;

/// The eigenvalue of a symmetric 3×3 A farthest from its mean m = ⅓ tr A, and whether it is
/// the largest. With D = A − m I, r = √(J₂/3), s = J₃/(2r³) = cos 3θ, the root
/// y = cos θ ∈ [√3/2, 1] of 4y³ − 3y = |s| (θ ∈ [0, π/6]) is well conditioned (slope ≥ 6) and
/// found by Newton from a quadratic fit; the eigenvalue is m + 2 sign(s) r y, separated from
/// both others by ≥ √3 r. Accurate to a few ulp relative to the largest |eigenvalue|.
struct IsolatedEigenvalue {
  double value;
  double largest;  ///< 1 if it is the largest, else 0 (a double: keeps the loop vectorisable)
};
BRAINSHIFT_ALWAYS_INLINE IsolatedEigenvalue isolatedEigenvalue(double A00, double A11, double A22, double A12,
                                                               double A02, double A01) {
  const double m = (A00 + A11 + A22) * (1.0 / 3.0), D00 = A00 - m, D11 = A11 - m, D22 = A22 - m;
  const double J2 = 0.5 * (D00 * D00 + D11 * D11 + D22 * D22) + A12 * A12 + A02 * A02 + A01 * A01;
  const double J3 = D00 * (D11 * D22 - A12 * A12) - A01 * (A01 * D22 - A12 * A02) + A02 * (A01 * A12 - D11 * A02);
  const bool aniso = J2 > kIsotropicJ2;
  const double r = aniso ? std::sqrt(J2 * (1.0 / 3.0)) : 0.0, rs = aniso ? r : 1.0;
  const double s = 0.5 * J3 / (rs * rs * rs), ts = s < 0 ? -s : s, t = ts < 1.0 ? ts : 1.0;
  double y = 0.8660254037844386 + t * (0.1568381 - 0.0228635 * t);  // y(0), y(1), y′(1) of cos(acos(t)/3)
#pragma GCC unroll 3
  for (int it = 0; it < 3; ++it) y -= (y * (4.0 * y * y - 3.0) - t) / (12.0 * y * y - 3.0);  // error ← 2 error²
  return {m + 2.0 * (s < 0 ? -r : r) * y, s < 0 ? 0.0 : 1.0};
}

/// P = F S of the N-term Ogden solid of ogden.h (fictitious stress S̄ = 2∂W̄/∂C̄):
///   S̄ = g(C̄),  g(c) = Σ_p w_p c^(k_p),  w_p = 2μ_p/α_p,  k_p = α_p/2 − 1,
///   P = J^(−2/3) [F S̄ − ⅓ (S̄:C) F⁻ᵀ] + J κ (J − 1) F⁻ᵀ,  J = √det C  (isochoric_split.h).
/// Eigenvalues c_max ≥ c_mid ≥ c_min of C̄ in closed form (isolatedEigenvalue, see the code
/// for why they stay accurate over many decades); node a is whichever of c_max, c_min lies
/// farther from b = c_mid, so only b and c may coincide; C̄ = m I + D, d_i = c_i − m.
/// Matrix function: Newton interpolation of g on the nodes c_a, c_b, c_c,
///   S̄ = g_a I + g[a,b] (D − d_a I) + g[a,b,c] (D − d_a I)(D − d_b I)
///     = (g_a − d_a g[a,b] + d_a d_b g[a,b,c]) I + (g[a,b] + d_c g[a,b,c]) D + g[a,b,c] D²,
/// exact for any symmetric C̄ whose eigenvalues are the nodes. First divided differences
/// without cancellation, with their limit k c^(k−1) on coincident nodes:
///   c^k[x, y] = y^(k−1) expm1(k ρ)/expm1(ρ),   ρ = ln x − ln y;
/// g[a,b,c] = (g[a,b] − g[b,c])/(c_a − c_c) has a denominator ≥ half the spread, and on
/// c_a = c_c (D → 0) its limit ½ g″(m). Near-coincident eigenvalues: the √ε error of
/// c_b − c_c (a discriminant near 0) shifts the interpolant at the true eigenvalues only by
/// O(ε · spread³ · g‴), and the cancellation error of g[a,b,c] (≈ ε g′/spread) multiplies
/// D² = O(spread²), so S̄ keeps ~ε relative accuracy.
template <int N>
BRAINSHIFT_ALWAYS_INLINE void pk1(const double* w, const double* k, double kappa, const double* F, double* P) {
  // C = Fᵀ F (symmetric), cof F = J F⁻ᵀ, J = det F
  const double C00 = F[0] * F[0] + F[3] * F[3] + F[6] * F[6], C11 = F[1] * F[1] + F[4] * F[4] + F[7] * F[7];
  const double C22 = F[2] * F[2] + F[5] * F[5] + F[8] * F[8], C12 = F[1] * F[2] + F[4] * F[5] + F[7] * F[8];
  const double C02 = F[0] * F[2] + F[3] * F[5] + F[6] * F[8], C01 = F[0] * F[1] + F[3] * F[4] + F[6] * F[7];
  const double c0 = F[4] * F[8] - F[5] * F[7], c1 = F[5] * F[6] - F[3] * F[8], c2 = F[3] * F[7] - F[4] * F[6];
  const double c3 = F[2] * F[7] - F[1] * F[8], c4 = F[0] * F[8] - F[2] * F[6], c5 = F[1] * F[6] - F[0] * F[7];
  const double c6 = F[1] * F[5] - F[2] * F[4], c7 = F[2] * F[3] - F[0] * F[5], c8 = F[0] * F[4] - F[1] * F[3];
  // J = √det C = |det F| (as Ogden::stress: an inverted element gets its mirror image's
  // stress, finite, and the element loop reports it), F⁻ᵀ = cof F / det F
  const double detF = F[0] * c0 + F[1] * c1 + F[2] * c2, J = detF < 0 ? -detF : detF;
  const double Jm13 = invCbrt(J), Jm23 = Jm13 * Jm13, Jinv = detF < 0 ? -Jm23 * Jm13 : Jm23 * Jm13;
  // C̄ = m I + D
  const double m = Jm23 * (C00 + C11 + C22) * (1.0 / 3.0);
  const double D00 = Jm23 * C00 - m, D11 = Jm23 * C11 - m, D22 = Jm23 * C22 - m;
  const double D12 = Jm23 * C12, D02 = Jm23 * C02, D01 = Jm23 * C01;
  // Eigenvalues c_max ≥ c_mid ≥ c_min of C̄, each to ~ulp relative even when they span many
  // decades (crushed elements): the isolated eigenvalue of C̄ or of C̄⁻¹ = J^(−4/3) (cof F)ᵀ cof F
  // is the largest of that matrix (one of the two always is), so m + d has no cancellation;
  // the other two solve x² − σx + π = 0 with σ, π from det C̄ = 1 and the invariants
  // Ī₁ = J^(−2/3) |F|², Ī₂ = J^(−4/3) |cof F|² (sums of squares, accurate).
  const double G00 = c0 * c0 + c3 * c3 + c6 * c6, G11 = c1 * c1 + c4 * c4 + c7 * c7, G22 = c2 * c2 + c5 * c5 + c8 * c8;
  const double G12 = c1 * c2 + c4 * c5 + c7 * c8, G02 = c0 * c2 + c3 * c5 + c6 * c8, G01 = c0 * c1 + c3 * c4 + c6 * c7;
  const double Jm43 = Jm23 * Jm23, I1b = 3.0 * m, I2b = Jm43 * (G00 + G11 + G22);
  const IsolatedEigenvalue eC = isolatedEigenvalue(Jm23 * C00, Jm23 * C11, Jm23 * C22, D12, D02, D01);
  const IsolatedEigenvalue eB = isolatedEigenvalue(Jm43 * G00, Jm43 * G11, Jm43 * G22, Jm43 * G12, Jm43 * G02, Jm43 * G01);
  // c_max = eC: c_mid c_min = 1/c_max, c_mid + c_min = (Ī₂ − 1/c_max)/c_max
  const double p1 = 1.0 / eC.value, s1 = (I2b - p1) * p1, q1 = s1 * s1 - 4.0 * p1;
  const double mid1 = 0.5 * (s1 + std::sqrt(q1 > 0 ? q1 : 0.0));
  // c_min = 1/eB: the other eigenvalues β of C̄⁻¹ have β₂β₃ = c_min, β₂ + β₃ = (Ī₁ − c_min) c_min
  const double p2 = 1.0 / eB.value, s2 = (I1b - p2) * p2, q2 = s2 * s2 - 4.0 * p2;
  const double beta2 = 0.5 * (s2 + std::sqrt(q2 > 0 ? q2 : 0.0));
  const bool useC = eC.largest > 0;
  const double cmax = useC ? eC.value : beta2 / p2, cmid = useC ? mid1 : 1.0 / beta2, cmin = useC ? p1 / mid1 : p2;
  // Newton nodes: a the eigenvalue farther from c_mid (separated), b = c_mid, c the third
  const bool topA = cmax - cmid >= cmid - cmin;
  const double ca = topA ? cmax : cmin, cb = cmid, cc = topA ? cmin : cmax;
  const double da = ca - m, db = cb - m, dc = cc - m;
  const double la = logPositive(ca), lb = logPositive(cb), lc = logPositive(cc);
  const double rab = la - lb, rbc = lb - lc;
  double unused, Eab, Ebc;
  expExpm1(rab, unused, Eab);
  expExpm1(rbc, unused, Ebc);
  const bool sepAB = Eab != 0.0, sepBC = Ebc != 0.0;
  const double iab = 1.0 / (sepAB ? Eab : 1.0), ibc = 1.0 / (sepBC ? Ebc : 1.0), icb = 1.0 / cb, icc = 1.0 / cc;
  double ga = 0, gab = 0, gbc = 0, g2 = 0;
#pragma GCC unroll 4
  for (int p = 0; p < N; ++p) {
    double pc, eab, ebc;
    expExpm1(k[p] * lc, pc, unused);  // c_c^k
    expExpm1(k[p] * rab, unused, eab);
    expExpm1(k[p] * rbc, unused, ebc);
    const double pb = pc + pc * ebc, pa = pb + pb * eab;  // c_b^k, c_a^k
    ga += w[p] * pa;
    gab += w[p] * pb * icb * (sepAB ? eab * iab : k[p]);
    gbc += w[p] * pc * icc * (sepBC ? ebc * ibc : k[p]);
    g2 += w[p] * 0.5 * k[p] * (k[p] - 1.0) * pc * icc * icc;
  }
  const bool sepAC = ca != cc;
  const double g3 = sepAC ? (gab - gbc) / (sepAC ? ca - cc : 1.0) : g2;  // g[a,b,c]
  const double b0 = ga - da * gab + da * db * g3, b1 = gab + dc * g3;
  // S̄ = b0 I + b1 D + g3 D²
  const double S00 = b0 + b1 * D00 + g3 * (D00 * D00 + D01 * D01 + D02 * D02);
  const double S11 = b0 + b1 * D11 + g3 * (D01 * D01 + D11 * D11 + D12 * D12);
  const double S22 = b0 + b1 * D22 + g3 * (D02 * D02 + D12 * D12 + D22 * D22);
  const double S12 = b1 * D12 + g3 * (D01 * D02 + D11 * D12 + D12 * D22);
  const double S02 = b1 * D02 + g3 * (D00 * D02 + D01 * D12 + D02 * D22);
  const double S01 = b1 * D01 + g3 * (D00 * D01 + D01 * D11 + D02 * D12);
  const double SC = S00 * C00 + S11 * C11 + S22 * C22 + 2.0 * (S12 * C12 + S02 * C02 + S01 * C01);
  // P = J^(−2/3) F S̄ + [κ (J − 1) J − ⅓ J^(−2/3) S̄:C] cof F / det F
  const double bf = (kappa * (J - 1.0) * J - Jm23 * SC * (1.0 / 3.0)) * Jinv;
  const double Sm[9] = {S00, S01, S02, S01, S11, S12, S02, S12, S22};
  const double cof[9] = {c0, c1, c2, c3, c4, c5, c6, c7, c8};
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) {
#pragma GCC unroll 3
    for (int j = 0; j < 3; ++j) {
      const double FS = F[3 * i] * Sm[j] + F[3 * i + 1] * Sm[3 + j] + F[3 * i + 2] * Sm[6 + j];
      P[3 * i + j] = Jm23 * FS + bf * cof[3 * i + j];
    }
  }
}

}  // namespace brainshift::ogden_kernel
