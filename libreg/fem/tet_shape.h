#pragma once
// Shape functions of linear (4-node) and quadratic (10-node) tetrahedra in barycentric
// coordinates L = (L0, L1, L2, L3), and the quadrature rule used with them.
#include <Eigen/Core>
#include <array>

namespace brainshift {

/// Local edge (a, b) of quadratic node 4 + e (midside of vertices a and b).
inline constexpr int kTetEdge[6][2] = {{0, 1}, {1, 2}, {0, 2}, {0, 3}, {1, 3}, {2, 3}};

/// 4-point rule, exact for polynomials of degree 2: barycentric points and weights
/// (weights sum to 1; multiply by the tet volume).
struct TetQuadrature {
  static constexpr int kPoints = 4;
  std::array<Eigen::Vector4d, kPoints> L;
  std::array<double, kPoints> w;
};
TetQuadrature tetQuadrature4();

/// ∂N_a/∂L_b of the 10-node tet at barycentric point L (10×4): vertices N_a = L_a(2L_a − 1),
/// midsides N_4+e = 4 L_a L_b.
Eigen::Matrix<double, 10, 4> quadraticShapeBaryGradient(const Eigen::Vector4d& L);
/// N_a of the 10-node tet at L.
Eigen::Matrix<double, 10, 1> quadraticShape(const Eigen::Vector4d& L);

}  // namespace brainshift
