#include "fem/tet_shape.h"

namespace brainshift {

TetQuadrature tetQuadrature4() {
  const double a = 0.5854101966249685, b = 0.1381966011250105;
  TetQuadrature q;
  for (int p = 0; p < 4; ++p) {
    q.L[p] = Eigen::Vector4d::Constant(b);
    q.L[p][p] = a;
    q.w[p] = 0.25;
  }
  return q;
}

Eigen::Matrix<double, 10, 4> quadraticShapeBaryGradient(const Eigen::Vector4d& L) {
  Eigen::Matrix<double, 10, 4> G = Eigen::Matrix<double, 10, 4>::Zero();
  for (int a = 0; a < 4; ++a) G(a, a) = 4 * L[a] - 1;
  for (int e = 0; e < 6; ++e) {
    const int a = kTetEdge[e][0], b = kTetEdge[e][1];
    G(4 + e, a) = 4 * L[b];
    G(4 + e, b) = 4 * L[a];
  }
  return G;
}

Eigen::Matrix<double, 10, 1> quadraticShape(const Eigen::Vector4d& L) {
  Eigen::Matrix<double, 10, 1> N;
  for (int a = 0; a < 4; ++a) N[a] = L[a] * (2 * L[a] - 1);
  for (int e = 0; e < 6; ++e) N[4 + e] = 4 * L[kTetEdge[e][0]] * L[kTetEdge[e][1]];
  return N;
}

}  // namespace brainshift
