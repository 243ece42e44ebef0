// splitNonManifold: two tets touching along one edge give an exterior surface with a
// non-manifold edge; after the split every edge has two faces, the geometry is unchanged,
// and inside/outside signs of the contact surface are right next to the former edge.
#include <gtest/gtest.h>

#include "core/error.h"
#include "core/tet_mesh.h"
#include "manifold_surface.h"
#include "mesh/rigid_surface_aabb.h"

namespace brainshift {
namespace {

TetMesh twoTetsSharingAnEdge() {
  TetMesh m;
  m.X.resize(3, 6);
  m.X << 0, 0, 1, 1, -1, -1,  //
      0, 0, -0.5, 0.5, -0.5, 0.5,  //
      0, 1, 0.5, 0.5, 0.5, 0.5;
  m.tets.resize(4, 2);
  m.tets << 0, 0, 1, 1, 2, 4, 3, 5;
  m.labels = Eigen::VectorXi::Ones(2);
  for (int t = 0; t < 2; ++t)
    if (tetVolume(m, t) < 0) std::swap(m.tets(2, t), m.tets(3, t));
  computeBoundaryFacets(m);
  return m;
}

TEST(SplitNonManifold, TwoTetsOnOneEdgeBecomeAcceptedWithoutMovingGeometry) {
  const TetMesh m = twoTetsSharingAnEdge();
  const TriangleSurface s = exteriorSurface(m);
  ASSERT_EQ(s.F.cols(), 8);
  EXPECT_GT(countNonManifoldEdges(s), 0);

  int edges = 0, vertices = 0;
  const TriangleSurface t = splitNonManifold(s, &edges, &vertices);
  EXPECT_EQ(edges, 1);
  EXPECT_EQ(vertices, 2);  // both ends of the shared edge get a second copy
  EXPECT_EQ(countNonManifoldEdges(t), 0);
  ASSERT_EQ(t.F.cols(), s.F.cols());
  for (Eigen::Index f = 0; f < s.F.cols(); ++f)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(t.V.col(t.F(c, f)), s.V.col(s.F(c, f)));

  const auto surface = makeRigidSurface(t);
  const SurfaceQuery inA = surface->query(Eigen::Vector3d(0.6, 0.0, 0.5));
  const SurfaceQuery inB = surface->query(Eigen::Vector3d(-0.6, 0.0, 0.5));
  const SurfaceQuery between = surface->query(Eigen::Vector3d(0.0, 0.5, 0.5));
  const SurfaceQuery nearEdge = surface->query(Eigen::Vector3d(0.0, 0.05, 0.5));  // 0.05 from the split edge, in the gap
  EXPECT_LT(inA.signedDistance, 0);
  EXPECT_LT(inB.signedDistance, 0);
  EXPECT_GT(between.signedDistance, 0);
  EXPECT_GT(nearEdge.signedDistance, 0);
  EXPECT_LT(nearEdge.signedDistance, 0.05 + 1e-12);  // the edge is 0.05 away: nothing is farther
}

TEST(SplitNonManifold, ManifoldSurfaceIsUnchanged) {
  TetMesh m = twoTetsSharingAnEdge();
  m.tets.conservativeResize(4, 1);
  m.labels.conservativeResize(1);
  computeBoundaryFacets(m);
  const TriangleSurface s = exteriorSurface(m);
  int edges = -1, vertices = -1;
  const TriangleSurface t = splitNonManifold(s, &edges, &vertices);
  EXPECT_EQ(edges, 0);
  EXPECT_EQ(vertices, 0);
  EXPECT_EQ(t.F, s.F);
  EXPECT_EQ(t.V, s.V);
}

}  // namespace
}  // namespace brainshift
