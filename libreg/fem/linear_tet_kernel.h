#pragma once
// Internal: vectorisable element kernels of the 4-node Total Lagrangian tet.
//   F = I + Σ_a u_a ⊗ ∂N_a/∂X = I + Σ_{a=1..3} (u_a − u_0) ⊗ ∂N_a/∂X
//   f_a = V0 P ∂N_a/∂X,  f_0 = −(f_1 + f_2 + f_3)
// Nodal averaging (Bonet & Burton 1998; per material region: Joldes, Wittek & Miller 2009):
//   J_s = Σ_{e∋s} V0_e J_e / Σ_{e∋s} V0_e     for each (node, region) slot s
//   J̄_e = ¼ Σ_corners J_s,   P = P(F) + κ (J̄_e − J_e) cof F
// i.e. the volumetric stress is κ (J̄ − 1) cof F = J p(J̄) F⁻ᵀ: the Cauchy pressure of the
// averaged volume change acting on the element. This is the exact gradient of
//   Π = Σ_e V0_e W̄(C̄_e) + Σ_s (V_s/4) U(J_s),   V_s = Σ_{e∋s} V0_e.
#include <algorithm>
#include <climits>
#include <cmath>

#include "fem/fe_model_data.h"

namespace brainshift::kernel {

/// P = F S(FᵀF): every kernel material has an inline hot-loop pk1 (row-major F, P).
template <class Mat>
BRAINSHIFT_ALWAYS_INLINE void pk1(const Mat& m, const double* F, double* P) {
  m.pk1(F, P);
}

/// Smallest J seen and the first kernel slot with J ≤ 0 or NaN.
struct RangeCheck {
  double minJ = 1e300;
  int firstBad = INT_MAX;
};

constexpr int kBlock = 32;  // tets per SIMD block (buffers stay in L1)

/// Binds the arrays of LinearTetData to local restrict pointers (plain locals, so the
/// compiler keeps them in registers and vectorises across tets).
#define BRAINSHIFT_LINEAR_TET_POINTERS(g)                                                          \
  const int* __restrict n0_ = (g).node[0].data();                                                  \
  const int* __restrict n1_ = (g).node[1].data();                                                  \
  const int* __restrict n2_ = (g).node[2].data();                                                  \
  const int* __restrict n3_ = (g).node[3].data();                                                  \
  const double* __restrict b0_ = (g).B[0].data();                                                  \
  const double* __restrict b1_ = (g).B[1].data();                                                  \
  const double* __restrict b2_ = (g).B[2].data();                                                  \
  const double* __restrict b3_ = (g).B[3].data();                                                  \
  const double* __restrict b4_ = (g).B[4].data();                                                  \
  const double* __restrict b5_ = (g).B[5].data();                                                  \
  const double* __restrict b6_ = (g).B[6].data();                                                  \
  const double* __restrict b7_ = (g).B[7].data();                                                  \
  const double* __restrict b8_ = (g).B[8].data();                                                  \
  const double* __restrict v0_ = (g).V0.data()

/// F (row-major) of tet k; needs BRAINSHIFT_LINEAR_TET_POINTERS in scope.
#define BRAINSHIFT_LINEAR_TET_F(k, u, F)                                                           \
  do {                                                                                             \
    /* integer indices (not pointers) so that GCC emits gathers */                                 \
    const int i0_ = 3 * n0_[k], i1_ = 3 * n1_[k], i2_ = 3 * n2_[k], i3_ = 3 * n3_[k];              \
    const double B_[9] = {b0_[k], b1_[k], b2_[k], b3_[k], b4_[k], b5_[k], b6_[k], b7_[k], b8_[k]}; \
    _Pragma("GCC unroll 3") for (int i_ = 0; i_ < 3; ++i_) {                                       \
      const double x0_ = (u)[i0_ + i_];                                                            \
      const double d1_ = (u)[i1_ + i_] - x0_, d2_ = (u)[i2_ + i_] - x0_, d3_ = (u)[i3_ + i_] - x0_; \
      _Pragma("GCC unroll 3") for (int J_ = 0; J_ < 3; ++J_)                                       \
        (F)[3 * i_ + J_] = (i_ == J_ ? 1.0 : 0.0) + d1_ * B_[J_] + d2_ * B_[3 + J_] + d3_ * B_[6 + J_]; \
    }                                                                                              \
  } while (0)

/// F (row-major) of kernel slot k from the nodal displacements u (3×N, column-major).
inline void deformationGradient(const LinearTetData& g, int k, const double* u, double* F) {
  BRAINSHIFT_LINEAR_TET_POINTERS(g);
  (void)v0_;
  BRAINSHIFT_LINEAR_TET_F(k, u, F);
}

BRAINSHIFT_ALWAYS_INLINE double det3(const double* F) {
  return F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
         F[2] * (F[3] * F[7] - F[4] * F[6]);
}

/// Folds a block's J values into the check (J ≤ 0 or NaN marks the element bad).
inline void checkJ(const double* J, int n, int s0, RangeCheck& chk) {
  double jmin = chk.minJ;
  bool bad = false;
  for (int i = 0; i < n; ++i) {
    jmin = J[i] < jmin ? J[i] : jmin;
    bad |= !(J[i] > 0);
  }
  chk.minJ = jmin;
  if (bad)
    for (int i = 0; i < n; ++i)
      if (!(J[i] > 0)) {
        chk.firstBad = std::min(chk.firstBad, s0 + i);
        break;
      }
}

/// Pass 1 of nodal averaging: the current volume V0 J = det[x1 − x0, x2 − x0, x3 − x0] / 6
/// of kernel slots [begin, end) into vol[k], from the current positions x = X + u (no
/// shape-function data to stream; the force pass checks J). The slots then gather their
/// elements' volumes (no scatter: each add would wait for the previous one's store).
inline void linearVolumes(const LinearTetData& g, int begin, int end, const double* __restrict x,
                          double* __restrict vol) {
  const int* __restrict n0p = g.node[0].data();
  const int* __restrict n1p = g.node[1].data();
  const int* __restrict n2p = g.node[2].data();
  const int* __restrict n3p = g.node[3].data();
#pragma GCC ivdep
  for (int k = begin; k < end; ++k) {
    const int i0 = 3 * n0p[k], i1 = 3 * n1p[k], i2 = 3 * n2p[k], i3 = 3 * n3p[k];
    double D[9];  // row-major: row c = coordinate c, column a = edge a
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) {
      const double x0 = x[i0 + c];
      D[3 * c] = x[i1 + c] - x0;
      D[3 * c + 1] = x[i2 + c] - x0;
      D[3 * c + 2] = x[i3 + c] - x0;
    }
    vol[k] = det3(D) / 6.0;  // as V0 (not bit-identical to V0 det F: J̄ carries round-off ~ε|X|/h)
  }
}

/// Internal forces of kernel slots [begin, end) of one region, added into f (3×N), or,
/// for interface ranges (fOut ≠ nullptr), written to fOut[12 (k − begin) + 3 corner + i].
template <class Mat, bool kAveraged>
void linearForces(const Mat& mat, double kappa, const LinearTetData& g, int begin, int end,
                  const double* __restrict u, double* __restrict f, double* __restrict fOut,
                  const double* __restrict slotJ, RangeCheck& chk) {
  BRAINSHIFT_LINEAR_TET_POINTERS(g);
  const int* __restrict s0p = kAveraged ? g.slot[0].data() : nullptr;
  const int* __restrict s1p = kAveraged ? g.slot[1].data() : nullptr;
  const int* __restrict s2p = kAveraged ? g.slot[2].data() : nullptr;
  const int* __restrict s3p = kAveraged ? g.slot[3].data() : nullptr;
  const Mat m = mat;  // local copy: no aliasing with the outputs
  alignas(64) double buf[12][kBlock], jb[kBlock];
  for (int s0 = begin; s0 < end; s0 += kBlock) {
    const int n = std::min(kBlock, end - s0);
#pragma GCC ivdep
    for (int i = 0; i < n; ++i) {
      const int k = s0 + i;
      double F[9], P[9];
      BRAINSHIFT_LINEAR_TET_F(k, u, F);
      pk1(m, F, P);
      const double J = det3(F);
      jb[i] = J;
      if constexpr (kAveraged) {
        const double Jbar =
            0.25 * (slotJ[s0p[k]] + slotJ[s1p[k]] + slotJ[s2p[k]] + slotJ[s3p[k]]);
        const double c = kappa * (Jbar - J);
        P[0] += c * (F[4] * F[8] - F[5] * F[7]); P[1] += c * (F[5] * F[6] - F[3] * F[8]);
        P[2] += c * (F[3] * F[7] - F[4] * F[6]); P[3] += c * (F[2] * F[7] - F[1] * F[8]);
        P[4] += c * (F[0] * F[8] - F[2] * F[6]); P[5] += c * (F[1] * F[6] - F[0] * F[7]);
        P[6] += c * (F[1] * F[5] - F[2] * F[4]); P[7] += c * (F[2] * F[3] - F[0] * F[5]);
        P[8] += c * (F[0] * F[4] - F[1] * F[3]);
      }
      const double V = v0_[k];
      const double B[9] = {b0_[k], b1_[k], b2_[k], b3_[k], b4_[k], b5_[k], b6_[k], b7_[k], b8_[k]};
#pragma GCC unroll 3
      for (int r = 0; r < 3; ++r) {
        double s = 0;
#pragma GCC unroll 3
        for (int a = 0; a < 3; ++a) {
          const double fa = V * (P[3 * r] * B[3 * a] + P[3 * r + 1] * B[3 * a + 1] + P[3 * r + 2] * B[3 * a + 2]);
          buf[3 * (a + 1) + r][i] = fa;
          s += fa;
        }
        buf[r][i] = -s;
      }
    }
    checkJ(jb, n, s0, chk);
    if (fOut) {
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < 12; ++j) fOut[12 * (s0 - begin + i) + j] = buf[j][i];
      continue;
    }
    for (int i = 0; i < n; ++i) {
      const int k = s0 + i;
      const int nodes[4] = {n0_[k], n1_[k], n2_[k], n3_[k]};
      for (int c = 0; c < 4; ++c) {
        double* fc = f + 3 * nodes[c];
        fc[0] += buf[3 * c][i];
        fc[1] += buf[3 * c + 1][i];
        fc[2] += buf[3 * c + 2][i];
      }
    }
  }
}

/// Ogden: dispatch on the term count once per range, so that the element loop runs the
/// branch-free Ogden::Fixed<N> kernel and vectorises (with a per-element branch on the count
/// it would not: GCC does not unswitch loops this large). More terms: Ogden::pk1 per element.
struct OgdenAnyTerms {
  const Ogden* model;
  void pk1(const double* F, double* P) const { model->pk1(F, P); }
};
template <bool kAveraged>
void ogdenLinearForces(const Ogden& mat, double kappa, const LinearTetData& g, int begin, int end, const double* u,
                       double* f, double* fOut, const double* slotJ, RangeCheck& chk) {
  if (mat.terms.size() == 1)
    linearForces<Ogden::Fixed<1>, kAveraged>(mat.fixed<1>(), kappa, g, begin, end, u, f, fOut, slotJ, chk);
  else if (mat.terms.size() == 2)
    linearForces<Ogden::Fixed<2>, kAveraged>(mat.fixed<2>(), kappa, g, begin, end, u, f, fOut, slotJ, chk);
  else
    linearForces<OgdenAnyTerms, kAveraged>(OgdenAnyTerms{&mat}, kappa, g, begin, end, u, f, fOut, slotJ, chk);
}
template <>
inline void linearForces<Ogden, true>(const Ogden& mat, double kappa, const LinearTetData& g, int begin, int end,
                                      const double* __restrict u, double* __restrict f, double* __restrict fOut,
                                      const double* __restrict slotJ, RangeCheck& chk) {
  ogdenLinearForces<true>(mat, kappa, g, begin, end, u, f, fOut, slotJ, chk);
}
template <>
inline void linearForces<Ogden, false>(const Ogden& mat, double kappa, const LinearTetData& g, int begin, int end,
                                       const double* __restrict u, double* __restrict f, double* __restrict fOut,
                                       const double* __restrict slotJ, RangeCheck& chk) {
  ogdenLinearForces<false>(mat, kappa, g, begin, end, u, f, fOut, slotJ, chk);
}

}  // namespace brainshift::kernel
