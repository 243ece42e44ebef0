#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "mesh/rigid_surface_aabb.h"

using namespace brainshift;

namespace {
// Closed cube [0,10]³, outward triangles (or inward when `flip`).
TriangleSurface cube(bool flip = false) {
  TriangleSurface s;
  s.V.resize(3, 8);
  for (int i = 0; i < 8; ++i) s.V.col(i) << 10 * (i & 1), 10 * ((i >> 1) & 1), 10 * ((i >> 2) & 1);
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  s.F.resize(3, 12);
  for (int f = 0; f < 6; ++f) {
    s.F.col(2 * f) << q[f][0], q[f][1], q[f][2];
    s.F.col(2 * f + 1) << q[f][0], q[f][2], q[f][3];
  }
  if (flip)
    for (int f = 0; f < 12; ++f) std::swap(s.F(1, f), s.F(2, f));
  return s;
}
}  // namespace

TEST(RigidSurface, SignedDistanceOnFacesEdgesAndVertices) {
  for (bool flip : {false, true}) {
    const auto S = makeRigidSurface(cube(flip));
    SurfaceQuery q = S->query({5, 5, 7});  // inside, nearest the top face
    EXPECT_NEAR(q.signedDistance, -3.0, 1e-12);
    EXPECT_TRUE(q.normal.isApprox(Eigen::Vector3d(0, 0, 1), 1e-12)) << q.normal.transpose() << " flip " << flip;
    q = S->query({5, 5, 12});  // outside above the top
    EXPECT_NEAR(q.signedDistance, 2.0, 1e-12);
    EXPECT_TRUE(q.closest.isApprox(Eigen::Vector3d(5, 5, 10)));
    q = S->query({12, 5, 12});  // outside near an edge: closest point on the edge
    EXPECT_NEAR(q.signedDistance, std::sqrt(8.0), 1e-12);
    EXPECT_TRUE(q.closest.isApprox(Eigen::Vector3d(10, 5, 10)));
    q = S->query({11, 11, 11});  // outside near a vertex
    EXPECT_NEAR(q.signedDistance, std::sqrt(3.0), 1e-12);
    q = S->query({9.5, 9.5, 9.5});  // inside near that vertex
    EXPECT_NEAR(q.signedDistance, -0.5, 1e-12);
    q = S->query({5, 5, 5});  // the centre: the sign must not depend on which triangle wins
    EXPECT_NEAR(q.signedDistance, -5.0, 1e-12);
  }
}

TEST(RigidSurface, OpenSurfaceIsRefused) {
  TriangleSurface s = cube();
  s.F.conservativeResize(3, 10);
  EXPECT_THROW(makeRigidSurface(s), InputError);
}
