#pragma once
// Internal: first elasticity tensor A = ∂P/∂F of the kernel materials and derivatives of
// J = det F, for tangent stiffness assembly. Index convention: (iJ) ↔ 3i + J.
#include <Eigen/Core>

#include "fem/fe_model_data.h"

namespace brainshift {

using Matrix9d = Eigen::Matrix<double, 9, 9>;

/// A_iJkL = δ_ik S_JL + F_iI F_kK ℂ_IJKL from S and the Voigt tangent ℂ at F.
Matrix9d firstElasticity(const Eigen::Matrix3d& F, const Eigen::Matrix3d& S, const Matrix6d& C);

/// P(F) and A(F) of a kernel material (linear elastic: P = σ(sym F − I), A = 𝔻).
void stressAndTangent(const KernelMaterial& m, const Eigen::Matrix3d& F, Eigen::Matrix3d& P, Matrix9d& A);

/// cof F = J F⁻ᵀ = ∂J/∂F.
Eigen::Matrix3d cofactor(const Eigen::Matrix3d& F);

/// ∂(cof F)_iJ/∂F_kL = ε_ikm ε_JLN F_mN = ∂²J/∂F∂F.
Matrix9d cofactorDerivative(const Eigen::Matrix3d& F);

/// Row-major flattening of a 3×3 matrix: v[3i + J] = A(i, J).
inline Eigen::Matrix<double, 9, 1> flatten(const Eigen::Matrix3d& A) {
  Eigen::Matrix<double, 9, 1> v;
  for (int i = 0; i < 3; ++i)
    for (int J = 0; J < 3; ++J) v[3 * i + J] = A(i, J);
  return v;
}

/// Element stiffness V0 Gᵀ A G for shape gradients D (K×3, row a = ∂N_a/∂X), in local
/// DOF order 3a + i.
template <int K>
Eigen::Matrix<double, 3 * K, 3 * K> elementStiffness(const Eigen::Matrix<double, K, 3>& D, const Matrix9d& A,
                                                     double V0) {
  Eigen::Matrix<double, 3 * K, 3 * K> Ke;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix<double, K, K> blk = V0 * D * A.template block<3, 3>(3 * i, 3 * k) * D.transpose();
      for (int a = 0; a < K; ++a)
        for (int b = 0; b < K; ++b) Ke(3 * a + i, 3 * b + k) = blk(a, b);
    }
  return Ke;
}

/// ∇_u J of an element: (∂J/∂u)_(3a+i) = (cof F)_iJ ∂N_a/∂X_J.
template <int K>
Eigen::Matrix<double, 3 * K, 1> jacobianGradient(const Eigen::Matrix<double, K, 3>& D, const Eigen::Matrix3d& F) {
  const Eigen::Matrix<double, 3, K> g = cofactor(F) * D.transpose();
  return Eigen::Map<const Eigen::Matrix<double, 3 * K, 1>>(g.data());
}

}  // namespace brainshift
