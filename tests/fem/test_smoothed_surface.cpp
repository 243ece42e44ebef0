// The smoothed contact surface against a sphere's closed-form distance: value, gradient and
// Hessian consistent to finite differences, level-set projections on their level, and a
// clearance test that never skips a point outside.
#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "fem/smoothed_surface.h"

using namespace brainshift;

namespace {
// Exact signed distance of a sphere of radius R about c.
struct Sphere final : RigidSurface {
  Eigen::Vector3d c{1.0, -2.0, 0.5};
  double R = 20;
  SurfaceQuery query(const Eigen::Vector3d& x) const override {
    SurfaceQuery q;
    q.normal = (x - c).normalized();
    q.closest = c + R * q.normal;
    q.signedDistance = (x - c).norm() - R;
    return q;
  }
};

struct Fixture {
  Sphere sphere;
  SmoothedSurfaceOptions o = [] {
    SmoothedSurfaceOptions so;
    so.spacing = 1.0;
    so.band = 10.0;  // exact to the B-spline where |d| < 10 − 2√3: the test's points are within 5 mm
    return so;
  }();
  SmoothedSurface phi{sphere, sphere.c.array() - sphere.R, sphere.c.array() + sphere.R, o};
};

// Points within a few mm of the sphere, in every direction.
std::vector<Eigen::Vector3d> nearSurface(const Sphere& s, int n, double depth) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> r(-depth, depth);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d dir = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    pts.push_back(s.c + (s.R + r(rng)) * dir);
  }
  return pts;
}
}  // namespace

// φ is |x − c| − R plus the approximating B-spline's leading error (s²/6) ∇²d = s²/(3r),
// its gradient the radial unit vector; derivatives match central differences of φ and ∇φ.
TEST(SmoothedSurface, MatchesTheSphereDistanceAndItsOwnDerivatives) {
  const Fixture f;
  double worstValue = 0, worstBias = 0, worstNormal = 0, worstGrad = 0, worstHess = 0;
  for (const Eigen::Vector3d& x : nearSurface(f.sphere, 200, 4.0)) {
    Eigen::Vector3d g;
    Eigen::Matrix3d H;
    const double v = f.phi.evaluate(x, g, &H);
    const double d = f.sphere.query(x).signedDistance, r = d + f.sphere.R;
    worstValue = std::max(worstValue, std::abs(v - d));
    worstBias = std::max(worstBias, std::abs(v - d - 1.0 / (3 * r)));  // s = 1
    worstNormal = std::max(worstNormal, (g - f.sphere.query(x).normal).norm());
    const double h = 1e-4;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(a);
      Eigen::Vector3d gp, gm;
      const double vp = f.phi.evaluate(x + e, gp), vm = f.phi.evaluate(x - e, gm);
      worstGrad = std::max(worstGrad, std::abs((vp - vm) / (2 * h) - g[a]));
      worstHess = std::max(worstHess, ((gp - gm) / (2 * h) - H.col(a)).cwiseAbs().maxCoeff());
    }
  }
  std::printf("sphere R 20, s 1: |φ − d| ≤ %.2e mm, |φ − d − s²/3r| ≤ %.2e mm, |∇φ − n| ≤ %.2e, FD gradient %.1e, "
              "FD Hessian %.1e\n", worstValue, worstBias, worstNormal, worstGrad, worstHess);
  EXPECT_LT(worstValue, 1.1 / (3 * 16.0));  // s²/(3r) at the innermost r = 16
  EXPECT_LT(worstBias, 1e-4);               // the next term is O(s⁴/r³)
  EXPECT_LT(worstNormal, 1e-2);
  EXPECT_LT(worstGrad, 1e-7);
  EXPECT_LT(worstHess, 1e-5);
  // The curvature: ∇²d = (I − n nᵀ)/r, so its trace near r = R is 2/R.
  Eigen::Vector3d g;
  Eigen::Matrix3d H;
  f.phi.evaluate(f.sphere.c + Eigen::Vector3d(0, f.sphere.R, 0), g, &H);
  EXPECT_NEAR(H.trace(), 2 / f.sphere.R, 0.05 * 2 / f.sphere.R);
}

// queryLevel's closest point lies on its level set, with x − closest normal to it.
TEST(SmoothedSurface, LevelQueriesProjectOntoTheirLevelSet) {
  const Fixture f;
  for (const double level : {0.0, -0.7, 0.4})
    for (const Eigen::Vector3d& x : nearSurface(f.sphere, 50, 3.0)) {
      const SurfaceQuery q = f.phi.queryLevel(x, level);
      Eigen::Vector3d g;
      EXPECT_NEAR(f.phi.evaluate(q.closest, g), level, 1e-9);
      EXPECT_NEAR(q.signedDistance, f.phi.evaluate(x, g) - level, 1e-15);
      // The closest point: x − closest is normal to the level set there.
      Eigen::Vector3d gc;
      f.phi.evaluate(q.closest, gc);
      const Eigen::Vector3d d = x - q.closest, n = gc.normalized();
      EXPECT_LT((d - d.dot(n) * n).norm(), 1e-8) << "not the closest point";
    }
}

// After a cached query, any point the cache declares inside is inside its level set.
TEST(SmoothedSurface, ClearanceTestNeverSkipsAPointOutside) {
  const Fixture f;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> step(-3.0, 3.0);
  int skipped = 0;
  for (const Eigen::Vector3d& x : nearSurface(f.sphere, 300, 5.0)) {
    SurfaceQueryCache cache;
    const double level = -0.5;
    f.phi.queryLevelCached(x, level, cache);
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector3d y = x + Eigen::Vector3d(step(rng), step(rng), step(rng));
      if (!cache.provablyInside(y)) continue;
      ++skipped;
      EXPECT_LT(f.phi.queryLevel(y, level).signedDistance, 0) << "skipped a point outside";
    }
  }
  EXPECT_GT(skipped, 100);  // the test is not vacuous
}

// The same near a box's edges and corners, where the sampled distance has kinks (its
// medial ridges inside, the rounded corners outside) and φ's gradient is not a unit vector.
TEST(SmoothedSurface, ClearanceTestNeverSkipsAPointOutsideAtKinks) {
  struct Box final : RigidSurface {  // exact signed distance of [0, 10]³
    SurfaceQuery query(const Eigen::Vector3d& x) const override {
      const Eigen::Vector3d q = (x - Eigen::Vector3d::Constant(5)).cwiseAbs() - Eigen::Vector3d::Constant(5);
      SurfaceQuery out;
      out.signedDistance = q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
      out.closest = x.cwiseMax(0.0).cwiseMin(10.0);  // (only signedDistance is sampled)
      out.normal = Eigen::Vector3d::UnitX();
      return out;
    }
  } box;
  SmoothedSurfaceOptions o;
  o.spacing = 0.5;
  const SmoothedSurface phi(box, Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(10), o);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> inward(-1.0, 3.0), step(-1.0, 1.0), pick(0, 1);
  int skipped = 0;
  for (int n = 0; n < 400; ++n) {
    // around a random corner, or a random point of an edge
    Eigen::Vector3d x;
    for (int a = 0; a < 3; ++a) x[a] = pick(rng) < 0.5 ? inward(rng) : 10.0 - inward(rng);
    if (n % 2) x[n % 3] = 10 * pick(rng);
    for (double level : {-0.5, 0.0, 0.3}) {
      SurfaceQueryCache cache;
      phi.queryLevelCached(x, level, cache);
      for (int k = 0; k < 10; ++k) {
        const Eigen::Vector3d y = x + Eigen::Vector3d(step(rng), step(rng), step(rng));
        if (!cache.provablyInside(y)) continue;
        ++skipped;
        EXPECT_LT(phi.queryLevel(y, level).signedDistance, 0) << "skipped a point outside at " << y.transpose();
      }
    }
  }
  EXPECT_GT(skipped, 100);  // the test is not vacuous
}

TEST(SmoothedSurface, BadOptionsAreNamed) {
  const Sphere s;
  SmoothedSurfaceOptions o;
  o.spacing = 0;
  try {
    SmoothedSurface p(s, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), o);
    FAIL() << "spacing 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("spacing"), std::string::npos) << e.what();
  }
  o.spacing = 1;
  o.band = 2;
  EXPECT_THROW(SmoothedSurface(s, Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones(), o), InputError);
  o.band = 0;
  o.spacing = 1e-3;  // a 200 mm box: 8e15 nodes, refused before allocating
  try {
    SmoothedSurface p(s, Eigen::Vector3d::Constant(-100), Eigen::Vector3d::Constant(100), o);
    FAIL() << "a grid of 8e15 nodes accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("use a larger spacing"), std::string::npos) << e.what();
  }
}
