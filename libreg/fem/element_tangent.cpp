#include "fem/element_tangent.h"

#include <type_traits>

namespace brainshift {

Matrix9d firstElasticity(const Eigen::Matrix3d& F, const Eigen::Matrix3d& S, const Matrix6d& C) {
  Matrix9d A;
  // FC_(iJ)(kL) = F_iI ℂ_IJKL F_kK
  for (int J = 0; J < 3; ++J)
    for (int L = 0; L < 3; ++L) {
      Eigen::Matrix3d c;  // c(I, K) = ℂ_IJKL
      for (int I = 0; I < 3; ++I)
        for (int K = 0; K < 3; ++K) c(I, K) = C(voigtIndex(I, J), voigtIndex(K, L));
      const Eigen::Matrix3d fcf = F * c * F.transpose();  // (i, k)
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) A(3 * i + J, 3 * k + L) = fcf(i, k) + (i == k ? S(J, L) : 0.0);
    }
  return A;
}

void stressAndTangent(const KernelMaterial& m, const Eigen::Matrix3d& F, Eigen::Matrix3d& P, Matrix9d& A) {
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, LinearElastic>) {
          P = x.stress(0.5 * (F + F.transpose()) - Eigen::Matrix3d::Identity());
          A.setZero();
          for (int i = 0; i < 3; ++i)
            for (int J = 0; J < 3; ++J) {
              if (i == J)
                for (int k = 0; k < 3; ++k) A(3 * i + i, 3 * k + k) += x.lambda;
              A(3 * i + J, 3 * i + J) += x.mu;
              A(3 * i + J, 3 * J + i) += x.mu;
            }
        } else {
          const Eigen::Matrix3d C = F.transpose() * F;
          const Eigen::Matrix3d S = x.stress(C);
          P = F * S;
          A = firstElasticity(F, S, x.tangent(C));
        }
      },
      m);
}

Eigen::Matrix3d cofactor(const Eigen::Matrix3d& F) {
  Eigen::Matrix3d c;
  c << F(1, 1) * F(2, 2) - F(1, 2) * F(2, 1), F(1, 2) * F(2, 0) - F(1, 0) * F(2, 2), F(1, 0) * F(2, 1) - F(1, 1) * F(2, 0),
      F(0, 2) * F(2, 1) - F(0, 1) * F(2, 2), F(0, 0) * F(2, 2) - F(0, 2) * F(2, 0), F(0, 1) * F(2, 0) - F(0, 0) * F(2, 1),
      F(0, 1) * F(1, 2) - F(0, 2) * F(1, 1), F(0, 2) * F(1, 0) - F(0, 0) * F(1, 2), F(0, 0) * F(1, 1) - F(0, 1) * F(1, 0);
  return c;
}

Matrix9d cofactorDerivative(const Eigen::Matrix3d& F) {
  auto eps = [](int a, int b, int c) { return (a - b) * (b - c) * (c - a) / 2; };
  Matrix9d D = Matrix9d::Zero();
  for (int i = 0; i < 3; ++i)
    for (int J = 0; J < 3; ++J)
      for (int k = 0; k < 3; ++k)
        for (int L = 0; L < 3; ++L) {
          double v = 0;
          for (int m = 0; m < 3; ++m)
            for (int N = 0; N < 3; ++N) v += eps(i, k, m) * eps(J, L, N) * F(m, N);
          D(3 * i + J, 3 * k + L) = v;
        }
  return D;
}

}  // namespace brainshift
