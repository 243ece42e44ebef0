// Harmonic fill of nodes the mechanics leaves out (voids), and label outlines as surfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "mesh/harmonic_fill.h"
#include "mesh/label_surface.h"
#include "mesh/image_mesher.h"

using namespace brainshift;

namespace {
// Ball of radius 12 (label 1) around a ball of radius 6 (label 2), 1 mm voxels.
TetMesh ballMesh() {
  LabelImage img;
  img.geometry.size = {32, 32, 32};
  img.data.resize(img.geometry.voxelCount());
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) {
        const double r = (Eigen::Vector3d(i, j, k) - Eigen::Vector3d(15.5, 15.5, 15.5)).norm();
        img.data[img.geometry.linear(i, j, k)] = r < 6 ? 2 : r < 12 ? 1 : 0;
      }
  ImageMeshOptions o;
  o.sizeMm = 2.5;
  return meshLabelImage(img, o);
}
}  // namespace

TEST(HarmonicFill, SubMeshKeepsTheSolidAndFillFollowsItsWalls) {
  const TetMesh m = ballMesh();
  std::vector<bool> keep(static_cast<std::size_t>(m.tetCount()));
  int solidTets = 0;
  for (int t = 0; t < m.tetCount(); ++t) solidTets += (keep[t] = m.labels[t] == 1);
  std::vector<int> nodeOf;
  const TetMesh s = subMesh(m, keep, nodeOf);
  ASSERT_EQ(s.tetCount(), solidTets);
  ASSERT_EQ(s.nodeCount(), static_cast<int>(nodeOf.size()));
  for (int i = 0; i < s.nodeCount(); ++i) ASSERT_EQ(s.X.col(i), m.X.col(nodeOf[i]));
  for (int t = 0; t < s.tetCount(); ++t) ASSERT_GT(tetVolume(s, t), 0);
  ASSERT_LT(s.nodeCount(), m.nodeCount());  // the inner ball has nodes of its own

  std::vector<bool> known(static_cast<std::size_t>(m.nodeCount()), false);
  for (int n : nodeOf) known[n] = true;
  // A translation of the walls is reproduced exactly inside.
  Eigen::Matrix3Xd u = Eigen::Matrix3Xd::Zero(3, m.nodeCount());
  for (int n : nodeOf) u.col(n) = Eigen::Vector3d(1.5, -2.0, 0.25);
  harmonicFill(m, known, u);
  for (int i = 0; i < m.nodeCount(); ++i) ASSERT_LT((u.col(i) - Eigen::Vector3d(1.5, -2.0, 0.25)).norm(), 1e-9) << i;
  // Arbitrary wall values: filled values obey the maximum principle and the mean-value
  // equation holds at every filled node.
  u = Eigen::Matrix3Xd::Zero(3, m.nodeCount());
  for (int n : nodeOf) u.col(n) = Eigen::Vector3d(std::sin(m.X(0, n)), std::cos(m.X(1, n)), m.X(2, n) * 0.1);
  const Eigen::Matrix3Xd known0 = u;
  harmonicFill(m, known, u);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (int n : nodeOf) lo = lo.cwiseMin(known0.col(n)), hi = hi.cwiseMax(known0.col(n));
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(m.nodeCount()));
  for (int t = 0; t < m.tetCount(); ++t)
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        if (a != b) adj[m.tets(a, t)].push_back(m.tets(b, t));
  int filled = 0;
  for (int i = 0; i < m.nodeCount(); ++i) {
    if (known[i]) {
      ASSERT_EQ(u.col(i), known0.col(i));
      continue;
    }
    ++filled;
    ASSERT_TRUE((u.col(i).array() >= lo.array() - 1e-12).all() && (u.col(i).array() <= hi.array() + 1e-12).all());
    std::sort(adj[i].begin(), adj[i].end());
    adj[i].erase(std::unique(adj[i].begin(), adj[i].end()), adj[i].end());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int j : adj[i]) mean += u.col(j);
    mean /= static_cast<double>(adj[i].size());
    EXPECT_LT((u.col(i) - mean).norm(), 1e-9) << i;
  }
  EXPECT_GT(filled, 0);
}

TEST(LabelSurface, SphereOutlineOnSlicedGridIsWhereTheSphereIs) {
  // Ball of radius 10 mm on 1 × 1 × 2.5 mm voxels (intraop-like slices), oblique origin.
  LabelImage img;
  auto& g = img.geometry;
  g.size = {32, 32, 14};
  g.spacing = {1.0, 1.0, 2.5};
  g.origin = {-20.0, 5.0, 30.0};
  const Eigen::Vector3d c = g.indexToPhysical(Eigen::Vector3d(15.5, 15.5, 6.5));
  img.data.resize(g.voxelCount());
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        img.data[g.linear(i, j, k)] = (g.indexToPhysical(Eigen::Vector3d(i, j, k)) - c).norm() < 10 ? 3 : 1;
  const TriangleSurface s = labelSurface(img, {3}, 1.0, "ball");
  ASSERT_GT(s.F.cols(), 100);
  double worst = 0;
  for (Eigen::Index v = 0; v < s.V.cols(); ++v) worst = std::max(worst, std::abs((s.V.col(v) - c).norm() - 10.0));
  EXPECT_LT(worst, 1.3);  // half a slice of staircase, softened by the smoothing
  EXPECT_THROW(labelSurface(img, {7}, 1.0, "ball"), InputError);
}
