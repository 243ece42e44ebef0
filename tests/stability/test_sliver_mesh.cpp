// A box mesh with deliberately made slivers (interior nodes pushed until one neighbouring tet
// keeps 1e-3 of its volume): the patch test still holds exactly for every formulation, and
// dynamic relaxation still converges to the affine solution.
#include <gtest/gtest.h>

#include <cmath>

#include "../fem/fem_test_util.h"
#include "stability_util.h"

using namespace brainshift;
using namespace brainshift::stability;

namespace {

constexpr double kRho = 1e-3;  // g/mm³

// Moves node `n` towards the face opposite it in one of its tets until the first of its
// tets (volume linear in the node's position) keeps `keep` of its volume.
void makeSliverAt(TetMesh& m, int n, double keep) {
  std::vector<int> around;
  for (int t = 0; t < m.tetCount(); ++t)
    for (int a = 0; a < 4; ++a)
      if (m.tets(a, t) == n) around.push_back(t);
  // gradient of tet t's volume with respect to node n: ±(face normal × area)/3
  auto gradient = [&](int t) {
    const Eigen::Vector3d x0 = m.X.col(n);
    Eigen::Vector3d g;
    for (int c = 0; c < 3; ++c) {
      m.X(c, n) = x0[c] + 1;
      const double vp = tetVolume(m, t);
      m.X(c, n) = x0[c];
      g[c] = vp - tetVolume(m, t);  // exact: the volume is affine in each coordinate
    }
    return g;
  };
  const Eigen::Vector3d d = -gradient(around.front()).normalized();
  double step = 1e300;
  for (int t : around) {
    const double rate = gradient(t).dot(d);  // dV/ds along d
    if (rate < 0) step = std::min(step, (1 - keep) * tetVolume(m, t) / -rate);
  }
  m.X.col(n) += step * d;
}

// 6√2·V / (longest edge)³: 1 for the regular tet, → 0 for slivers.
double shapeQuality(const TetMesh& m, int t) {
  double lmax = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) lmax = std::max(lmax, (m.X.col(m.tets(a, t)) - m.X.col(m.tets(b, t))).norm());
  return 6 * std::sqrt(2.0) * tetVolume(m, t) / std::pow(lmax, 3);
}

// 4³-cell 8 mm box; four interior grid nodes two cells apart (no shared tet) each squash
// one of their tets to `keep` of its volume.
struct SliverBox {
  TetMesh mesh;
  double L = 8;
  double worstQuality = 1;
  explicit SliverBox(double keep) {
    BoxMeshOptions o;
    o.nx = o.ny = o.nz = 4;
    o.size = Eigen::Vector3d::Constant(L);
    mesh = boxMesh(o);
    for (const auto& ijk : {Eigen::Vector3i(1, 1, 1), Eigen::Vector3i(3, 1, 3), Eigen::Vector3i(1, 3, 3),
                            Eigen::Vector3i(3, 3, 1)}) {
      const Eigen::Vector3d x = ijk.cast<double>() * (L / 4);
      for (int n = 0; n < mesh.nodeCount(); ++n)
        if ((mesh.X.col(n) - x).norm() < 1e-9) makeSliverAt(mesh, n, keep);
    }
    computeBoundaryFacets(mesh);
    for (int t = 0; t < mesh.tetCount(); ++t) worstQuality = std::min(worstQuality, shapeQuality(mesh, t));
  }
};

}  // namespace

TEST(SliverMesh, SliversArePresentAndStillPositive) {
  for (double keep : {1e-2, 1e-3}) {
  const SliverBox b(keep);
  double minV = 1e300;
  int slivers = 0;
  for (int t = 0; t < b.mesh.tetCount(); ++t) {
    minV = std::min(minV, tetVolume(b.mesh, t));
    slivers += shapeQuality(b.mesh, t) < 1e-2;
  }
  std::printf("sliver box: %d tets with quality < 1e-2, worst quality %.2e, min volume %.2e mm^3 (regular cell tet %.3f)\n",
              slivers, b.worstQuality, minV, 8.0 / 6);
  EXPECT_GT(minV, 0.0);
  EXPECT_LT(b.worstQuality, 0.5 * keep);
  EXPECT_GE(slivers, 4);
  }
}

// Affine u = (A − I) X on every node: interior nodes carry no net force (≤ 1e-9 of the
// boundary force scale), for every formulation, slivers included.
TEST(SliverMesh, PatchTestInteriorForcesVanish) {
  const SliverBox b(1e-3);
  Eigen::Matrix3d A;
  A << 1.12, 0.07, -0.04, 0.03, 0.91, 0.06, -0.05, 0.02, 1.08;
  for (TetFormulation f : test::allFormulations()) {
    const FeModel model(b.mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.49), kRho}}, {f, 0});
    const Eigen::Matrix3Xd u = test::affineField(model, A);
    ForceWorkspace ws = model.makeWorkspace();
    Eigen::Matrix3Xd force;
    const ForceCheck fc = model.internalForce(u, force, ws);
    ASSERT_LT(fc.invertedElement, 0);
    const std::vector<bool> bnd = test::onBoundary(model, 0, b.L);
    double interior = 0, scale = 0;
    for (int n = 0; n < model.nodeCount(); ++n)
      (bnd[n] ? scale : interior) = std::max(bnd[n] ? scale : interior, force.col(n).norm());
    std::printf("  %s: max interior |f| %.2e uN, boundary scale %.2e uN\n", test::formulationName(f), interior, scale);
    EXPECT_TRUE(force.allFinite());
    EXPECT_LT(interior, 1e-9 * scale) << test::formulationName(f);
  }
}

namespace {
// The affine field of the patch test imposed on the box boundary only.
struct AffineBoundary {
  Eigen::Matrix3Xd exact;
  BoundaryConditions bc;
  AffineBoundary(const FeModel& model, double L) {
    Eigen::Matrix3d A;
    A << 1.1, 0.05, 0.0, -0.03, 0.92, 0.04, 0.02, -0.01, 1.05;
    exact = test::affineField(model, A);
    const std::vector<bool> bnd = test::onBoundary(model, 0, L);
    for (int n = 0; n < model.nodeCount(); ++n)
      if (bnd[n]) bc.prescribed.push_back({n, exact.col(n), {true, true, true}});
  }
};
}  // namespace

// Slivers of quality ~3e-3 (1 % of their volume left), affine field imposed on the
// boundary: Newton reproduces it inside to rounding, DR converges to it within tolerance.
TEST(SliverMesh, SolversReproduceTheAffineFieldInside) {
  const SliverBox b(1e-2);
  const FeModel model(b.mesh, {{1, Ogden::fromYoungPoisson(3000, -4.7, 0.49), kRho}});
  const AffineBoundary ab(model, b.L);
  const Eigen::Matrix3Xd& exact = ab.exact;
  const BoundaryConditions& bc = ab.bc;
  Eigen::Matrix3Xd un, ud;
  const SolveReport rn = solveNewton(model, bc, un);
  ASSERT_EQ(rn.status, SolveStatus::Converged) << rn.message;
  EXPECT_LT(maxNodalDifference(un, exact), 1e-8);
  DynamicRelaxationOptions o;
  o.tolerance = 1e-3;
  const SolveReport rd = solveDynamicRelaxation(model, bc, ud, o);
  std::printf("sliver box: Newton %d it, error %.2e mm; DR %s in %d steps, error %.2e mm (tol %.1e)\n", rn.iterations,
              maxNodalDifference(un, exact), toString(rd.status), rd.iterations, maxNodalDifference(ud, exact),
              o.tolerance);
  ASSERT_EQ(rd.status, SolveStatus::Converged) << rd.message;
  EXPECT_TRUE(ud.allFinite());
  EXPECT_LE(maxNodalDifference(ud, exact), o.tolerance);
}

// Slivers of quality ~3e-4 (0.1 % of their volume left): DR either converges to the affine
// field within its tolerance or stops with a status (here MaxIterations within a 10000-step
// budget), u finite either way.
TEST(SliverMesh, ExtremeSliversDynamicRelaxationReportsAStatus) {
  const SliverBox b(1e-3);
  const FeModel model(b.mesh, {{1, Ogden::fromYoungPoisson(3000, -4.7, 0.49), kRho}});
  const AffineBoundary ab(model, b.L);
  DynamicRelaxationOptions o;
  o.maxIterations = 10000;
  Eigen::Matrix3Xd u;
  const SolveReport r = solveDynamicRelaxation(model, ab.bc, u, o);
  const double err = maxNodalDifference(u, ab.exact);
  std::printf("extreme slivers, tol %.2g mm: %s, actual error %.3g mm\n", o.tolerance, r.message.c_str(), err);
  ASSERT_TRUE(u.allFinite());
  if (r.converged())
    EXPECT_LE(err, o.tolerance);
  else
    EXPECT_EQ(r.status, SolveStatus::MaxIterations) << r.message;
}

// ... and never claims convergence while the actual error exceeds the tolerance.
TEST(SliverMesh, ExtremeSliversDynamicRelaxationNeverConvergesFalsely) {
  // (Before the residual half of the convergence test, DR reported Converged here at 0.03–0.3 mm
  // with an actual error of 0.68 mm: the heavily mass-scaled sliver nodes barely move.)
  const SliverBox b(1e-3);
  const FeModel model(b.mesh, {{1, Ogden::fromYoungPoisson(3000, -4.7, 0.49), kRho}});
  const AffineBoundary ab(model, b.L);
  for (double tol : {0.3, 0.1, 0.03}) {
    DynamicRelaxationOptions o;
    o.tolerance = tol;
    o.maxIterations = 50000;
    Eigen::Matrix3Xd u;
    const SolveReport r = solveDynamicRelaxation(model, ab.bc, u, o);
    std::printf("  tol %.2g mm: %s; actual error %.3g mm\n", tol, toString(r.status), maxNodalDifference(u, ab.exact));
    ASSERT_TRUE(u.allFinite());
    if (r.converged()) {
      EXPECT_LE(maxNodalDifference(u, ab.exact), tol) << r.message;
    } else {
      EXPECT_EQ(r.status, SolveStatus::MaxIterations) << r.message;
    }
  }
}
