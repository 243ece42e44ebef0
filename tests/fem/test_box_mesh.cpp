#include <gtest/gtest.h>

#include "fem/box_mesh.h"

using namespace brainshift;

TEST(BoxMesh, PositiveTetsFillTheBox) {
  BoxMeshOptions o;
  o.nx = 3; o.ny = 4; o.nz = 2;
  o.size = Eigen::Vector3d(6, 8, 3);
  o.jitter = 0.2;
  const TetMesh m = boxMesh(o);
  EXPECT_EQ(m.tetCount(), 6 * 3 * 4 * 2);
  EXPECT_EQ(m.nodeCount(), 4 * 5 * 3);
  double V = 0;
  for (int t = 0; t < m.tetCount(); ++t) {
    EXPECT_GT(tetVolume(m, t), 0);
    V += tetVolume(m, t);
  }
  EXPECT_NEAR(V, 6 * 8 * 3, 1e-10);
  // 2 triangles per boundary cell face
  EXPECT_EQ(m.facets.cols(), 2 * 2 * (3 * 4 + 4 * 2 + 3 * 2));
  // boundary nodes stay on their faces
  for (int n = 0; n < m.nodeCount(); ++n)
    for (int c = 0; c < 3; ++c) {
      const double x = m.X(c, n);
      EXPECT_TRUE(x >= -1e-12 && x <= o.size[c] + 1e-12);
    }
}
