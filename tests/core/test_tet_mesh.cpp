#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "core/morton.h"
#include "core/tet_mesh.h"

using namespace brainshift;

namespace {
// Unit cube split into 6 positive tets around the main diagonal 0–6 (Kuhn subdivision).
TetMesh cube(int labelOfFirstThree, int labelOfRest) {
  TetMesh m;
  m.X.resize(3, 8);
  for (int i = 0; i < 8; ++i) m.X.col(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  // vertex ids: bit0 = x, bit1 = y, bit2 = z; path 0→a→b→7 along axes
  const int paths[6][2] = {{1, 3}, {1, 5}, {2, 3}, {2, 6}, {4, 5}, {4, 6}};
  m.tets.resize(4, 6);
  m.labels.resize(6);
  for (int t = 0; t < 6; ++t) {
    m.tets.col(t) << 0, paths[t][0], paths[t][1], 7;
    if (tetVolume(m, t) < 0) std::swap(m.tets(2, t), m.tets(3, t));
    m.labels[t] = t < 3 ? labelOfFirstThree : labelOfRest;
  }
  return m;
}
}  // namespace

TEST(TetMesh, VolumesArePositiveAndSumToOne) {
  TetMesh m = cube(1, 1);
  double v = 0;
  for (int t = 0; t < m.tetCount(); ++t) {
    EXPECT_GT(tetVolume(m, t), 0);
    v += tetVolume(m, t);
  }
  EXPECT_NEAR(v, 1.0, 1e-14);
}

TEST(TetMesh, ExteriorFacetsCloseTheCubeWithOutwardNormals) {
  TetMesh m = cube(1, 1);
  computeBoundaryFacets(m);
  ASSERT_EQ(m.facets.cols(), 12);  // 6 faces × 2 triangles
  // Divergence theorem: Σ (centroid · n) A over a closed outward surface = 3 V.
  double flux = 0;
  for (Eigen::Index f = 0; f < m.facets.cols(); ++f) {
    const Eigen::Vector3d a = m.X.col(m.facets(0, f)), b = m.X.col(m.facets(1, f)), c = m.X.col(m.facets(2, f));
    flux += ((a + b + c) / 3).dot((b - a).cross(c - a)) / 2;
    EXPECT_EQ(m.facetLabels(0, f), 1);
    EXPECT_EQ(m.facetLabels(1, f), 0);
  }
  EXPECT_NEAR(flux, 3.0, 1e-12);
}

TEST(TetMesh, InterfaceFacetsCarryBothLabelsOnce) {
  TetMesh m = cube(2, 5);
  computeBoundaryFacets(m);
  int interfaces = 0;
  for (Eigen::Index f = 0; f < m.facets.cols(); ++f) {
    if (m.facetLabels(1, f) == 0) continue;
    ++interfaces;
    EXPECT_EQ(m.facetLabels(0, f), 2);  // owned by the smaller label
    EXPECT_EQ(m.facetLabels(1, f), 5);
  }
  EXPECT_GT(interfaces, 0);
  EXPECT_EQ(m.facets.cols() - interfaces, 12);
}

// Renumbering keeps every tet's corners (same positions, same order, so same orientation)
// and every boundary facet, and leaves the nodes in Morton order.
TEST(TetMesh, SortNodesSpatiallyKeepsGeometryAndOrdersNodesAlongTheCurve) {
  // two cubes side by side, nodes numbered in a scrambled order
  TetMesh a = cube(1, 2), m;
  m.X.resize(3, 16);
  m.tets.resize(4, 12);
  m.labels.resize(12);
  const int scramble[16] = {5, 12, 0, 9, 14, 3, 7, 10, 1, 15, 6, 11, 2, 13, 4, 8};
  for (int i = 0; i < 16; ++i) m.X.col(scramble[i]) = a.X.col(i % 8) + Eigen::Vector3d(i < 8 ? 0 : 1.5, 0, 0);
  for (int t = 0; t < 12; ++t) {
    for (int c = 0; c < 4; ++c) m.tets(c, t) = scramble[a.tets(c, t % 6) + (t < 6 ? 0 : 8)];
    m.labels[t] = a.labels[t % 6];
  }
  computeBoundaryFacets(m);
  const TetMesh before = m;
  sortNodesSpatially(m);
  ASSERT_EQ(m.nodeCount(), 16);
  for (int t = 0; t < 12; ++t) {
    EXPECT_EQ(m.labels[t], before.labels[t]);
    for (int c = 0; c < 4; ++c) EXPECT_EQ(m.X.col(m.tets(c, t)), before.X.col(before.tets(c, t)));
  }
  ASSERT_EQ(m.facets.cols(), before.facets.cols());
  for (Eigen::Index f = 0; f < m.facets.cols(); ++f)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(m.X.col(m.facets(c, f)), before.X.col(before.facets(c, f)));
  const std::vector<std::uint64_t> key = mortonKeys(m.X);
  EXPECT_TRUE(std::is_sorted(key.begin(), key.end()));
  const std::vector<std::uint64_t> keyBefore = mortonKeys(before.X);
  EXPECT_FALSE(std::is_sorted(keyBefore.begin(), keyBefore.end()));
}
