#include <gtest/gtest.h>

#include "fem/box_mesh.h"
#include "fem/quadratic_tet_mesh.h"
#include "fem/tet_shape.h"

using namespace brainshift;

TEST(QuadraticTetMesh, OneMidsideNodePerEdgeAtItsMidpoint) {
  BoxMeshOptions o;
  o.nx = 2; o.ny = 3; o.nz = 2;
  o.jitter = 0.15;
  const TetMesh m = boxMesh(o);
  const QuadraticTetMesh q = makeQuadratic(m);
  // Euler: V − E + F − T = 1 for a ball
  const int V = m.nodeCount(), T = m.tetCount(), Fb = static_cast<int>(m.facets.cols());
  const int E = q.nodeCount() - V;
  const int Fi = (4 * T - Fb) / 2 + Fb;
  EXPECT_EQ(V - E + Fi - T, 1);
  for (int t = 0; t < T; ++t)
    for (int e = 0; e < 6; ++e) {
      const int a = m.tets(kTetEdge[e][0], t), b = m.tets(kTetEdge[e][1], t);
      EXPECT_LT((q.X.col(q.tets(4 + e, t)) - 0.5 * (m.X.col(a) + m.X.col(b))).norm(), 1e-14);
    }
}

TEST(TetShape, PartitionOfUnityAndQuadratureExactness) {
  const TetQuadrature quad = tetQuadrature4();
  double sumW = 0, intL0sq = 0, intL1L2 = 0;
  for (int p = 0; p < 4; ++p) {
    sumW += quad.w[p];
    intL0sq += quad.w[p] * quad.L[p][0] * quad.L[p][0];
    intL1L2 += quad.w[p] * quad.L[p][1] * quad.L[p][2];
    EXPECT_NEAR(quadraticShape(quad.L[p]).sum(), 1.0, 1e-15);
    EXPECT_LT(quadraticShapeBaryGradient(quad.L[p]).colwise().sum().cwiseAbs().maxCoeff() - 0, 4.0 + 1e-12);
  }
  // (1/V)∫ L_i^2 = 2·3!/5! = 1/10, (1/V)∫ L_i L_j = 3!/5! = 1/20
  EXPECT_NEAR(sumW, 1.0, 1e-15);
  EXPECT_NEAR(intL0sq, 0.1, 1e-15);
  EXPECT_NEAR(intL1L2, 0.05, 1e-15);
}
