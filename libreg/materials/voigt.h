#pragma once
// Symmetric second- and fourth-order tensors in Voigt form.
//
// A symmetric 3×3 tensor A is stored as the 6-vector of its components
//   v(A) = (A11, A22, A33, A23, A13, A12)          (tensor components, no factor 2).
// A fourth-order tensor ℂ with minor and major symmetries is stored as the 6×6 matrix
//   ℂv(a, b) = ℂ_ijkl,   a ↔ (i, j), b ↔ (k, l).
// Contractions over a symmetric index pair count off-diagonal pairs twice, so with the
// weight matrix W = diag(1, 1, 1, 2, 2, 2):
//   (ℂ : E)v = ℂv · W · v(E)  = ℂv · ε(E)  where ε(E) = (E11, E22, E33, 2E23, 2E13, 2E12)
//   (𝔸 : 𝔹)v = 𝔸v · W · 𝔹v.
#include <Eigen/Core>

namespace brainshift {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Index pairs (i, j) of the six Voigt slots.
inline constexpr int kVoigtPair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};

/// Voigt slot of the index pair (i, j) (symmetric).
constexpr int voigtIndex(int i, int j) {
  return i == j ? i : 6 - i - j;  // (1,2)→3, (0,2)→4, (0,1)→5
}

/// v(A): components of the symmetric part of A.
inline Vector6d toVoigt(const Eigen::Matrix3d& A) {
  Vector6d v;
  v << A(0, 0), A(1, 1), A(2, 2), 0.5 * (A(1, 2) + A(2, 1)), 0.5 * (A(0, 2) + A(2, 0)),
      0.5 * (A(0, 1) + A(1, 0));
  return v;
}

/// ε(E): strain-like Voigt vector with engineering shears (2E23, 2E13, 2E12).
inline Vector6d toVoigtStrain(const Eigen::Matrix3d& E) {
  Vector6d v = toVoigt(E);
  v.tail<3>() *= 2.0;
  return v;
}

/// The symmetric tensor whose components are v.
inline Eigen::Matrix3d fromVoigt(const Vector6d& v) {
  Eigen::Matrix3d A;
  A << v[0], v[5], v[4], v[5], v[1], v[3], v[4], v[3], v[2];
  return A;
}

/// Weight matrix W = diag(1, 1, 1, 2, 2, 2) of contractions over symmetric index pairs.
inline Vector6d voigtWeights() {
  Vector6d w;
  w << 1, 1, 1, 2, 2, 2;
  return w;
}

/// (A ⊗ B)_ijkl = A_ij B_kl.
inline Matrix6d dyad(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return toVoigt(A) * toVoigt(B).transpose();
}

/// (A ⊙ A)_ijkl = ½ (A_ik A_jl + A_il A_jk) for symmetric A (e.g. C⁻¹ ⊙ C⁻¹ = −∂C⁻¹/∂C).
inline Matrix6d symSquare(const Eigen::Matrix3d& A) {
  Matrix6d R;
  for (int a = 0; a < 6; ++a) {
    const int i = kVoigtPair[a][0], j = kVoigtPair[a][1];
    for (int b = 0; b < 6; ++b) {
      const int k = kVoigtPair[b][0], l = kVoigtPair[b][1];
      R(a, b) = 0.5 * (A(i, k) * A(j, l) + A(i, l) * A(j, k));
    }
  }
  return R;
}

/// Symmetric fourth-order identity 𝕀_ijkl = ½ (δ_ik δ_jl + δ_il δ_jk) = diag(1,1,1,½,½,½).
inline Matrix6d symIdentity() {
  Vector6d d;
  d << 1, 1, 1, 0.5, 0.5, 0.5;
  return d.asDiagonal();
}

}  // namespace brainshift
