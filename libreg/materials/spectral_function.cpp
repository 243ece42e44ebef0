#include "materials/spectral_function.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace brainshift {

Spectral spectralDecomposition(const Eigen::Matrix3d& A) {
  // Closed form first (fast); verified by the reconstruction residual, which the
  // iterative solver replaces when the closed form lost accuracy (clustered eigenvalues).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(A);
  const Eigen::Matrix3d n = es.eigenvectors();
  const double res = (n * es.eigenvalues().asDiagonal() * n.transpose() - A).cwiseAbs().maxCoeff() +
                     (n.transpose() * n - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() * A.cwiseAbs().maxCoeff();
  if (res <= 1e-14 * A.cwiseAbs().maxCoeff()) return {es.eigenvalues(), n};
  es.compute(A);
  return {es.eigenvalues(), es.eigenvectors()};
}

double powerDividedDifference(double x, double y, double k) {
  const double r = std::log(x / y);
  const double yk1 = std::pow(y, k - 1.0);
  if (r == 0.0) return k * yk1;
  return yk1 * std::expm1(k * r) / std::expm1(r);
}

Matrix6d spectralDerivative(const Spectral& s, const Eigen::Matrix3d& g1) {
  Matrix6d G = Matrix6d::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d ni = s.n.col(i), nj = s.n.col(j);
      const Eigen::Matrix3d Mij = 0.5 * (ni * nj.transpose() + nj * ni.transpose());
      const Vector6d v = toVoigt(Mij);
      G += g1(i, j) * v * v.transpose();
    }
  }
  return G;
}

}  // namespace brainshift
