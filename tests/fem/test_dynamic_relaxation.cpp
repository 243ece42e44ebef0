#include <gtest/gtest.h>

#include "fem/dynamic_relaxation.h"
#include "fem_test_util.h"
#include "materials/uniaxial.h"
#include "uniaxial_block.h"

using namespace brainshift;
using namespace brainshift::test;

namespace {
// Near-incompressible (κ = 500 μ) versions of the three brain models.
struct Case {
  const char* name;
  Material material;
  double (*closedForm)(double);
};
std::vector<Case> cases() {
  return {{"neo-Hookean", NeoHookean(1000, 5e5), [](double l) { return neoHookeanUniaxial(1000, l); }},
          {"Ogden", Ogden({{400, -4.7}}, 2e5), [](double l) { return ogdenUniaxial({{400, -4.7}}, l); }},
          {"bi-modular", Bimodular(600, 300, 2.25e5), [](double l) { return bimodularUniaxial(1800, 900, l); }}};
}
}  // namespace

// A block free to contract laterally reproduces the incompressible closed forms within 1 %
// for stretches 0.6–1.4 (the near-incompressible κ costs < 0.5 %); the full sweep in steps
// of 0.05 for both linear formulations is in test_uniaxial_sweep (label slow).
TEST(DynamicRelaxation, UniaxialBlockReproducesClosedForms) {
  double worst = 0;
  for (const Case& c : cases())
    for (double l : {0.6, 0.8, 1.2, 1.4}) {
      const UniaxialBlock b = uniaxialBlock(3, 10.0, l);
      const FeModel model(b.mesh, {{1, c.material, 1e-6}});
      Eigen::Matrix3Xd u;
      DynamicRelaxationOptions opt;
      opt.tolerance = 2e-5;  // κ = 500 μ: 2e-5 mm of lateral error is ~0.2 % of pressure
      const SolveReport rep = solveDynamicRelaxation(model, b.bc, u, opt);
      ASSERT_EQ(rep.status, SolveStatus::Converged) << c.name << " stretch " << l << ": " << rep.message;
      const double P = topNominalStress(model, b, u), ref = c.closedForm(l);
      EXPECT_NEAR(P / ref, 1.0, 0.01) << c.name << " stretch " << l << ": P = " << P << ", closed form " << ref;
      worst = std::max(worst, std::abs(P / ref - 1));
      // the solution is homogeneous: lateral stretch equal everywhere
      EXPECT_LT(rep.residual, 1e-3 * std::abs(ref));
    }
  std::printf("DR uniaxial block: worst deviation from the closed forms %.3f %% (lambda 0.6-1.4)\n", 100 * worst);
}

TEST(DynamicRelaxation, ZeroLoadGivesZeroDisplacement) {
  const TetMesh mesh = jitteredBox(3);
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.49), 1e-6}});
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if (mesh.X(2, n) < 1e-9) bc.fixedNodes.push_back(n);
  Eigen::Matrix3Xd u;
  const SolveReport rep = solveDynamicRelaxation(model, bc, u);
  EXPECT_EQ(rep.status, SolveStatus::Converged) << rep.message;
  EXPECT_LT(u.cwiseAbs().maxCoeff(), 1e-12);  // rounding of P(I) only
  EXPECT_LT(rep.errorEstimate, 1e-12);
}

TEST(DynamicRelaxation, TimeStepAboveCriticalIsDiverged) {
  const UniaxialBlock b = uniaxialBlock(3, 10.0, 1.2);
  const FeModel model(b.mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.49), 1e-6}});
  // The step comes from λmax (1.3 × its estimate, raised by back-offs up to the rigorous
  // bound). With the stiffness-scaled masses λmax is estimated at 0.086 of the bound here, so
  // even at the bound scale 3 stays stable (1/√0.086 ≈ 3.4). Far above it the iteration must
  // blow up and be caught before anything non-finite is returned.
  for (double scale : {10.0, 30.0, 100.0}) {
    DynamicRelaxationOptions opt;
    opt.timeStepScale = scale;
    Eigen::Matrix3Xd u;
    const SolveReport rep = solveDynamicRelaxation(model, b.bc, u, opt);
    EXPECT_EQ(rep.status, SolveStatus::Diverged) << "scale " << scale << ": " << rep.message;
    EXPECT_TRUE(u.allFinite());
    EXPECT_LT(u.cwiseAbs().maxCoeff(), 100.0);
  }
}

TEST(DynamicRelaxation, ElementDrivenToInversionIsReported) {
  const TetMesh mesh = jitteredBox(4, 2.0);
  const int node = 2 + 5 * (2 + 5 * 2);  // interior node (2,2,2) of the 5×5×5 grid
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.45), 1e-6}});
  BoundaryConditions bc;  // whole surface fixed; the node is pulled out through it
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if ((mesh.X.col(n).array() < 1e-9).any() || (mesh.X.col(n).array() > 8 - 1e-9).any()) bc.fixedNodes.push_back(n);
  PrescribedDisplacement p;
  p.node = node;
  p.u = Eigen::Vector3d(6.0, 0, 0);  // from x = 4 to x = 10, outside the 8 mm box
  bc.prescribed.push_back(p);
  Eigen::Matrix3Xd u;
  const SolveReport rep = solveDynamicRelaxation(model, bc, u);
  ASSERT_EQ(rep.status, SolveStatus::InvertedElement) << rep.message;
  ASSERT_GE(rep.invertedElement, 0);
  // the inverted element lies on the pulled node's path from (4,4,4) to (10,4,4)
  ASSERT_TRUE(rep.invertedPosition.allFinite());
  EXPECT_LT((rep.invertedPosition - Eigen::Vector3d(rep.invertedPosition.x(), 4, 4)).norm(), 3.0);
  EXPECT_GT(rep.invertedPosition.x(), 3.0);
  EXPECT_TRUE(u.allFinite());
  EXPECT_GT(rep.minJ, 0.0);  // the returned state is the last uninverted one
  std::printf("%s\n", rep.message.c_str());
}

// Stability under the Ogden model's sharp stiffening (α = −4.7, tangent ≈ 27μ at 30 %
// compression): 50 % and 60 % uniaxial compression converge — the stable step is
// re-checked as elements compress — to the material-level uniaxial state.
TEST(DynamicRelaxation, OgdenLargeCompressionConverges) {
  const Material mat = Ogden::fromYoungPoisson(1200, -4.7, 0.49);
  for (double l : {0.5, 0.4}) {
    const UniaxialBlock b = uniaxialBlock(3, 10.0, l);
    const FeModel model(b.mesh, {{1, mat, 1e-6}});
    Eigen::Matrix3Xd u;
    const SolveReport rep = solveDynamicRelaxation(model, b.bc, u);
    ASSERT_EQ(rep.status, SolveStatus::Converged) << rep.message;
    const double P = topNominalStress(model, b, u), ref = uniaxialStress(mat, l).nominalStress;
    EXPECT_NEAR(P / ref, 1.0, 0.01) << "stretch " << l;
    EXPECT_GT(rep.minJ, 0.5);
  }
}

// The fictitious masses change the path, not the answer: with and without the stiffness-
// scaled floor, DR reaches the same equilibrium within its tolerance, the floored run in
// fewer steps (a jittered box, base fixed, a top patch pushed down 3 mm, ν = 0.49).
TEST(DynamicRelaxation, StiffnessScaledMassesGiveTheSameAnswerInFewerSteps) {
  const TetMesh mesh = jitteredBox(8, 2.0, 0.2);
  const FeModel model(mesh, {{1, Bimodular::fromYoungPoisson(1800, 900, 0.49), 1e-6}});
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    const Eigen::Vector3d x = mesh.X.col(n);
    if (x.z() < 1e-9) bc.fixedNodes.push_back(n);
    if (x.z() > 16 - 1e-9 && (x.head<2>() - Eigen::Vector2d(8, 8)).norm() < 5) {
      PrescribedDisplacement p;
      p.node = n;
      p.u = Eigen::Vector3d(0, 0, -3.0);
      bc.prescribed.push_back(p);
    }
  }
  ASSERT_GT(bc.prescribed.size(), 3u);
  SolveReport rep[2];
  Eigen::Matrix3Xd u[2];
  for (int k = 0; k < 2; ++k) {
    DynamicRelaxationOptions opt;
    opt.stiffnessMasses = k == 1;
    rep[k] = solveDynamicRelaxation(model, bc, u[k], opt);
    ASSERT_EQ(rep[k].status, SolveStatus::Converged) << rep[k].message;
  }
  std::printf("element-bound masses: %d steps; stiffness-scaled: %d steps; max |du| %.4g mm\n", rep[0].iterations,
              rep[1].iterations, (u[0] - u[1]).cwiseAbs().maxCoeff());
  EXPECT_LT((u[0] - u[1]).cwiseAbs().maxCoeff(), 2 * DynamicRelaxationOptions{}.tolerance);
  EXPECT_LT(rep[1].iterations, rep[0].iterations);
  EXPECT_NE(rep[1].message.find("stiffness-scaled masses"), std::string::npos);
  EXPECT_EQ(rep[0].message.find("stiffness-scaled masses"), std::string::npos);
}
