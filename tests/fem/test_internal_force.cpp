#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "fem_test_util.h"
#include "materials/material.h"

using namespace brainshift;
using namespace brainshift::test;

TEST(InternalForce, ZeroDisplacementGivesZeroForce) {
  const TetMesh mesh = jitteredBox(3);
  for (TetFormulation f : allFormulations())
    for (const Material& mat : finiteStrainMaterials()) {
      const FeModel model(mesh, {{1, mat, 1e-6}}, {f, 0});
      ForceWorkspace ws = model.makeWorkspace();
      Eigen::Matrix3Xd force;
      const ForceCheck chk = model.internalForce(Eigen::Matrix3Xd::Zero(3, model.nodeCount()), force, ws);
      EXPECT_LT(force.cwiseAbs().maxCoeff(), 1e-9) << formulationName(f) << ", " << materialName(mat);
      EXPECT_NEAR(chk.minJ, 1.0, 1e-14);
      EXPECT_EQ(chk.invertedElement, -1);
    }
}

// Patch test: a homogeneous deformation u = (A − I)X on an irregular mesh has constant
// stress, so every interior node is in equilibrium, and the first moment of the nodal
// forces is the stress times the volume: Σ_a f_a ⊗ X_a = ∫ P dV = V P.
TEST(InternalForce, AffineDisplacementLeavesInteriorNodesInEquilibrium) {
  const int n = 4;
  const double h = 2.0, L = n * h;
  const TetMesh mesh = jitteredBox(n, h);
  Eigen::Matrix3d A;
  A << 1.12, 0.05, -0.02, 0.03, 0.93, 0.04, -0.01, -0.05, 1.06;
  std::vector<Material> mats = finiteStrainMaterials();
  mats.push_back(LinearElastic::fromYoungPoisson(3000, 0.45));
  for (TetFormulation f : allFormulations())
    for (const Material& mat : mats) {
      const FeModel model(mesh, {{1, mat, 1e-6}}, {f, 0});
      ForceWorkspace ws = model.makeWorkspace();
      Eigen::Matrix3Xd force;
      model.internalForce(affineField(model, A), force, ws);
      const std::vector<bool> bnd = onBoundary(model, 0, L);
      const Eigen::Matrix3d P = firstPiola(mat, A);
      const double scale = P.cwiseAbs().maxCoeff() * h * h;  // typical nodal force
      double worstInterior = 0;
      for (int i = 0; i < model.nodeCount(); ++i)
        if (!bnd[i]) worstInterior = std::max(worstInterior, force.col(i).cwiseAbs().maxCoeff());
      EXPECT_LT(worstInterior, 1e-10 * scale) << formulationName(f) << ", " << materialName(mat);
      const Eigen::Matrix3d moment = force * model.referencePositions().transpose();
      EXPECT_LT((moment - L * L * L * P).cwiseAbs().maxCoeff(), 1e-10 * scale * L)
          << formulationName(f) << ", " << materialName(mat);
      EXPECT_LT(force.rowwise().sum().cwiseAbs().maxCoeff(), 1e-9 * scale) << "net force";
    }
}

// Rigid rotation by 90°: no force for any finite-strain model; linear elasticity (small
// strain ε = sym(∇u)) produces large spurious forces.
TEST(InternalForce, RigidRotationIsForceFreeExceptLinearElastic) {
  const TetMesh mesh = jitteredBox(3);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  std::vector<Material> mats = finiteStrainMaterials();
  mats.push_back(LinearElastic::fromYoungPoisson(3000, 0.45));
  for (TetFormulation f : allFormulations())
    for (const Material& mat : mats) {
      const FeModel model(mesh, {{1, mat, 1e-6}}, {f, 0});
      ForceWorkspace ws = model.makeWorkspace();
      Eigen::Matrix3Xd force;
      const ForceCheck chk = model.internalForce(affineField(model, R), force, ws);
      EXPECT_NEAR(chk.minJ, 1.0, 1e-12);
      const double fmax = force.cwiseAbs().maxCoeff();
      if (isSmallStrain(mat)) {
        EXPECT_GT(fmax, 100.0) << formulationName(f);  // E = 3000 Pa, h = 2 mm: O(1e3) µN
      } else {
        EXPECT_LT(fmax, 1e-8) << formulationName(f) << ", " << materialName(mat);
      }
    }
}

// internalForce is the exact gradient of strainEnergy, for every formulation, with two
// material regions (nodal averaging is per region on the interface).
TEST(InternalForce, IsTheGradientOfTheStrainEnergy) {
  TetMesh mesh = jitteredBox(3);
  for (int t = 0; t < mesh.tetCount(); ++t) mesh.labels[t] = mesh.X(0, mesh.tets(0, t)) < 3 ? 1 : 2;
  const std::vector<RegionMaterial> regions{{1, NeoHookean::fromYoungPoisson(3000, 0.45), 1e-6},
                                            {2, Bimodular::fromYoungPoisson(1800, 900, 0.49), 1e-6}};
  const std::vector<RegionMaterial> ogden{{1, Ogden::fromYoungPoisson(1200, -4.7, 0.45), 1e-6},
                                          {2, NeoHookean::fromYoungPoisson(500, 0.3), 1e-6}};
  std::mt19937 rng(7);
  std::normal_distribution<double> N01;
  for (TetFormulation f : allFormulations())
    for (const auto& regs : {regions, ogden}) {
      const FeModel model(mesh, regs, {f, 0});
      Eigen::Matrix3Xd u(3, model.nodeCount()), du(3, model.nodeCount());
      for (int i = 0; i < u.size(); ++i) {
        u.data()[i] = 0.04 * N01(rng);
        du.data()[i] = N01(rng);
      }
      ForceWorkspace ws = model.makeWorkspace();
      Eigen::Matrix3Xd force;
      ASSERT_GT(model.internalForce(u, force, ws).minJ, 0.2) << formulationName(f);
      const double hstep = 1e-6;
      const double fd = (model.strainEnergy(u + hstep * du) - model.strainEnergy(u - hstep * du)) / (2 * hstep);
      const double an = (force.array() * du.array()).sum();
      EXPECT_NEAR(fd / an, 1.0, 1e-6) << formulationName(f);
    }
}

TEST(InternalForce, IndependentOfThreadCount) {
  const TetMesh mesh = jitteredBox(6, 1.0);
  std::mt19937 rng(11);
  std::normal_distribution<double> N01;
  for (TetFormulation f : allFormulations()) {
    const FeModel one(mesh, {{1, Bimodular::fromYoungPoisson(1800, 900, 0.49), 1e-6}}, {f, 1});
    const FeModel two(mesh, {{1, Bimodular::fromYoungPoisson(1800, 900, 0.49), 1e-6}}, {f, 2});
    Eigen::Matrix3Xd u(3, one.nodeCount());
    for (int i = 0; i < u.size(); ++i) u.data()[i] = 0.05 * N01(rng);
    ForceWorkspace w1 = one.makeWorkspace(), w2 = two.makeWorkspace();
    Eigen::Matrix3Xd f1, f2;
    one.internalForce(u, f1, w1);
    two.internalForce(u, f2, w2);
    EXPECT_LT((f1 - f2).cwiseAbs().maxCoeff(), 1e-11 * f1.cwiseAbs().maxCoeff()) << formulationName(f);
  }
}

TEST(InternalForce, ReportsAnInvertedElement) {
  const TetMesh mesh = jitteredBox(4);
  const int node = 2 + 5 * (2 + 5 * 2);  // interior node (2,2,2)
  for (TetFormulation f : allFormulations()) {
    const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.45), 1e-6}}, {f, 0});
    Eigen::Matrix3Xd u = Eigen::Matrix3Xd::Zero(3, model.nodeCount());
    u.col(node) << 6.0, 5.0, 4.5;  // far through the neighbouring tets
    ForceWorkspace ws = model.makeWorkspace();
    Eigen::Matrix3Xd force;
    const ForceCheck chk = model.internalForce(u, force, ws);
    ASSERT_GE(chk.invertedElement, 0) << formulationName(f);
    EXPECT_LE(chk.minJ, 0.0);
    const Eigen::VectorXi nodes = model.elementNodes(chk.invertedElement);
    EXPECT_TRUE((nodes.array() == node).any()) << formulationName(f);
  }
}

// The cached stiffness bound re-evaluates exactly the tets whose F moved by more than the
// tolerance (returning the full evaluation there) and keeps the cached value elsewhere.
TEST(StiffnessBound, CacheReevaluatesOnlyTetsWhoseDeformationMoved) {
  const TetMesh mesh = test::jitteredBox(4);
  const FeModel model(mesh, {{1, Ogden::fromYoungPoisson(1200, -4.7, 0.45), 1e-6}},
                      {TetFormulation::NodalAveragedPressure, 2});
  const int N = model.nodeCount(), M = model.elementCount();
  const Eigen::Matrix3Xd& X = model.referencePositions();
  // u1: 20 % compression along z; u2 adds a shear growing with x beyond x = 4
  Eigen::Matrix3Xd u1 = Eigen::Matrix3Xd::Zero(3, N);
  u1.row(2) = -0.2 * X.row(2);
  Eigen::Matrix3Xd u2 = u1;
  for (int n = 0; n < N; ++n) u2(2, n) += 0.02 * std::pow(std::max(0.0, X(0, n) - 4), 2);
  auto deformationGradient = [&](const Eigen::Matrix3Xd& u, int e) {
    const Eigen::VectorXi n = model.elementNodes(e);
    Eigen::Matrix3d dX, du;
    for (int a = 0; a < 3; ++a) {
      dX.col(a) = X.col(n[a + 1]) - X.col(n[0]);
      du.col(a) = u.col(n[a + 1]) - u.col(n[0]);
    }
    return Eigen::Matrix3d(Eigen::Matrix3d::Identity() + du * dX.inverse());
  };
  StiffnessBoundCache cache;
  Eigen::VectorXd cached, full1, full2;
  model.stiffnessBound(u1, cached, cache);
  model.stiffnessBound(u1, full1);
  ASSERT_EQ(cached.size(), M);
  for (int e = 0; e < M; ++e) EXPECT_EQ(cached[e], full1[e]);  // the first call evaluates every tet
  model.stiffnessBound(u2, cached, cache);
  model.stiffnessBound(u2, full2);
  int kept = 0, evaluated = 0;
  for (int e = 0; e < M; ++e) {
    const double moved = (deformationGradient(u2, e) - deformationGradient(u1, e)).cwiseAbs().maxCoeff();
    if (std::abs(moved - cache.tolerance) < 1e-9) continue;  // round-off decides
    if (moved <= cache.tolerance) {
      EXPECT_EQ(cached[e], full1[e]) << "element " << e << ", F moved by " << moved;
      ++kept;
    } else {
      EXPECT_EQ(cached[e], full2[e]) << "element " << e << ", F moved by " << moved;
      EXPECT_NE(full2[e], full1[e]);
      ++evaluated;
    }
  }
  EXPECT_GT(kept, M / 4);
  EXPECT_GT(evaluated, M / 10);
  // a negative tolerance evaluates every tet
  cache.tolerance = -1;
  model.stiffnessBound(u2, cached, cache);
  for (int e = 0; e < M; ++e) EXPECT_EQ(cached[e], full2[e]);
}
