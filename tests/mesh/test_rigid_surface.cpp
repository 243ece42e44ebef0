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

namespace {
// Closed latitude–longitude sphere of radius r (outward triangles), poles included.
TriangleSurface uvSphere(double r, int rings, int segments) {
  TriangleSurface s;
  const int nv = 2 + (rings - 1) * segments;
  s.V.resize(3, nv);
  s.V.col(0) << 0, 0, r;
  s.V.col(nv - 1) << 0, 0, -r;
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / segments;
      s.V.col(1 + (i - 1) * segments + j) << r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph),
          r * std::cos(th);
    }
  std::vector<Eigen::Vector3i> F;
  auto v = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) {
    F.emplace_back(0, v(1, j), v(1, j + 1));
    F.emplace_back(nv - 1, v(rings - 1, j + 1), v(rings - 1, j));
    for (int i = 1; i < rings - 1; ++i) {
      F.emplace_back(v(i, j), v(i + 1, j), v(i + 1, j + 1));
      F.emplace_back(v(i, j), v(i + 1, j + 1), v(i, j + 1));
    }
  }
  s.F.resize(3, static_cast<Eigen::Index>(F.size()));
  for (std::size_t f = 0; f < F.size(); ++f) s.F.col(static_cast<Eigen::Index>(f)) = F[f];
  return s;
}
}  // namespace

// Cached queries (the contact solver's path) must give exactly the uncached answer for a
// point that wanders on, inside and outside the surface, including across cache refreshes.
void expectCachedEqualsTree(double r, int rings, int segments, double stepMm) {
  const TriangleSurface sphere = uvSphere(r, rings, segments);
  const auto S = makeRigidSurface(sphere);
  std::srand(7);
  auto rnd = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  int refreshed = 0, insideSkips = 0;
  for (int walk = 0; walk < 40; ++walk) {
    // Start on a surface vertex (as a contact node of the mesh exterior does).
    Eigen::Vector3d x = sphere.V.col(std::rand() % sphere.V.cols());
    SurfaceQueryCache cache;
    for (int step = 0; step < 300; ++step) {
      x += stepMm * Eigen::Vector3d(rnd(), rnd(), rnd());
      if (cache.provablyInside(x)) {
        ++insideSkips;
        EXPECT_LT(S->query(x).signedDistance, 0);
        continue;
      }
      const Eigen::Vector3d before = cache.centre;
      const SurfaceQuery a = S->queryCached(x, cache), b = S->query(x);
      refreshed += !(before.array() == cache.centre.array()).all();
      ASSERT_NEAR(a.signedDistance, b.signedDistance, 1e-9) << "walk " << walk << " step " << step;
      ASSERT_LT((a.closest - b.closest).norm(), 1e-7);
      ASSERT_NEAR(a.normal.norm(), 1.0, 1e-12);
      // The sign agrees with the smooth sphere away from its facets' chord error.
      if (std::abs(x.norm() - r) > 0.006 * r) {
        EXPECT_EQ(a.signedDistance > 0, x.norm() > r);
      }
    }
  }
  EXPECT_GT(refreshed, 40);      // the walks left their caches' reach
  EXPECT_GT(insideSkips, 100);   // and went inside far enough to skip queries
}

TEST(RigidSurface, CachedQueryEqualsTreeQueryAlongRandomWalks) { expectCachedEqualsTree(50, 24, 48, 0.08); }

// Facets far smaller than the cache's ball (0.1–0.3 mm edges against a ≥ 1 mm ball): every
// candidate facet lies inside the ball. (The cache once gathered candidates with a CGAL
// Sphere_3, which intersects as a surface only and lost them: contact nodes on fine
// meshes then jumped to a farther facet and inverted their tets.)
TEST(RigidSurface, CachedQueryEqualsTreeQueryOnFacetsSmallerThanTheCache) { expectCachedEqualsTree(4, 40, 80, 0.05); }
