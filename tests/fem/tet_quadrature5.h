#pragma once
// 14-point quadrature on a tetrahedron, exact for polynomials of degree 5 (Walkington),
// for error norms and manufactured loads in the convergence tests.
#include <Eigen/Core>
#include <vector>

namespace brainshift::test {

struct QuadPoint {
  Eigen::Vector4d L;  ///< barycentric coordinates
  double w;           ///< weight (weights sum to 1; multiply by the volume)
};

inline std::vector<QuadPoint> tetQuadrature14() {
  std::vector<QuadPoint> q;
  const double a = 0.0927352503108912264, wa = 0.0734930431163619495;
  const double b = 0.310885919263300609, wb = 0.112687925718015850;
  const double c = 0.0455037041256496494, wc = 0.0425460207770814664;
  for (const auto& [x, w] : {std::pair{a, wa}, std::pair{b, wb}})
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector4d L = Eigen::Vector4d::Constant(x);
      L[k] = 1 - 3 * x;
      q.push_back({L, w});
    }
  const int pairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (const auto& p : pairs) {
    Eigen::Vector4d L = Eigen::Vector4d::Constant(0.5 - c);
    L[p[0]] = c;
    L[p[1]] = c;
    q.push_back({L, wc});
  }
  return q;
}

}  // namespace brainshift::test
