#include <gtest/gtest.h>

#include "fem/dynamic_relaxation.h"
#include "fem/newton_solver.h"
#include "fem/tangent_stiffness.h"
#include "fem_test_util.h"
#include "materials/uniaxial.h"
#include "uniaxial_block.h"

using namespace brainshift;
using namespace brainshift::test;

TEST(NewtonSolver, UniaxialBlockReproducesClosedForms) {
  const std::vector<std::pair<Material, double (*)(double)>> cases{
      {NeoHookean(1000, 5e5), [](double l) { return neoHookeanUniaxial(1000, l); }},
      {Ogden({{400, -4.7}}, 2e5), [](double l) { return ogdenUniaxial({{400, -4.7}}, l); }},
      {Bimodular(600, 300, 2.25e5), [](double l) { return bimodularUniaxial(1800, 900, l); }}};
  double worst = 0;
  for (const auto& [mat, closedForm] : cases)
    for (double l : {0.6, 0.7, 0.8, 0.9, 1.1, 1.2, 1.3, 1.4})
      for (TetFormulation f : {TetFormulation::NodalAveragedPressure, TetFormulation::Quadratic}) {
        const UniaxialBlock b = uniaxialBlock(2, 10.0, l);
        const FeModel model(b.mesh, {{1, mat, 1e-6}}, {f, 0});
        Eigen::Matrix3Xd u;
        const SolveReport rep = solveNewton(model, b.bc, u);
        ASSERT_EQ(rep.status, SolveStatus::Converged) << materialName(mat) << " " << l << ": " << rep.message;
        const double P = topNominalStress(model, b, u), ref = closedForm(l);
        EXPECT_NEAR(P / ref, 1.0, 0.01) << materialName(mat) << " stretch " << l;
        worst = std::max(worst, std::abs(P / ref - 1));
      }
  std::printf("Newton uniaxial block: worst deviation from the closed forms %.3f %%\n", 100 * worst);
}

// Patch test through the solver: affine displacement imposed on the boundary of an
// irregular mesh is reproduced exactly inside, for every formulation.
TEST(NewtonSolver, PatchTestReproducesAffineField) {
  const int n = 4;
  const double h = 2.0, L = n * h;
  const TetMesh mesh = jitteredBox(n, h);
  Eigen::Matrix3d A;
  A << 1.15, 0.08, -0.03, 0.02, 0.9, 0.05, -0.04, 0.03, 1.1;
  for (TetFormulation f : allFormulations())
    for (const Material& mat : {Material(Bimodular::fromYoungPoisson(1800, 900, 0.49)),
                                Material(Ogden::fromYoungPoisson(1200, -4.7, 0.45))}) {
      const FeModel model(mesh, {{1, mat, 1e-6}}, {f, 0});
      const Eigen::Matrix3Xd exact = affineField(model, A);
      const std::vector<bool> bnd = onBoundary(model, 0, L);
      BoundaryConditions bc;
      for (int i = 0; i < mesh.nodeCount(); ++i)
        if (bnd[i]) bc.prescribed.push_back({i, exact.col(i), {true, true, true}});
      Eigen::Matrix3Xd u;
      const SolveReport rep = solveNewton(model, bc, u);
      ASSERT_EQ(rep.status, SolveStatus::Converged) << rep.message;
      EXPECT_LT((u - exact).cwiseAbs().maxCoeff(), 1e-9) << formulationName(f) << ", " << materialName(mat);
    }
}

TEST(NewtonSolver, ZeroLoadGivesZeroDisplacement) {
  const TetMesh mesh = jitteredBox(3);
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.49), 1e-6}});
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if (mesh.X(2, n) < 1e-9) bc.fixedNodes.push_back(n);
  Eigen::Matrix3Xd u;
  const SolveReport rep = solveNewton(model, bc, u);
  EXPECT_EQ(rep.status, SolveStatus::Converged) << rep.message;
  EXPECT_LT(u.cwiseAbs().maxCoeff(), 1e-12);
}

namespace {
// A 24 × 24 × 16 mm jittered box, base fixed, an 8 × 8 mm patch of its top pushed 3 mm
// down, under gravity.
TetMesh indentedBoxMesh() {
  BoxMeshOptions o;
  o.nx = o.ny = 6;
  o.nz = 4;
  o.size = Eigen::Vector3d(24, 24, 16);
  o.jitter = 0.15;
  return boxMesh(o);
}
BoundaryConditions indentedBoxLoads(const TetMesh& mesh) {
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    const Eigen::Vector3d x = mesh.X.col(n);
    if (x.z() < 1e-9) bc.fixedNodes.push_back(n);
    if (x.z() > 16 - 1e-9 && std::abs(x.x() - 12) <= 4 + 1e-9 && std::abs(x.y() - 12) <= 4 + 1e-9)
      bc.prescribed.push_back({n, Eigen::Vector3d(0, 0, -3.0), {false, false, true}});
  }
  bc.gravity = Eigen::Vector3d(0, 0, -9810);
  return bc;
}
}  // namespace

// An indentation problem with both solvers: DR's actual error (against Newton, converged
// to 1e-8 mm) stays within its requested tolerance.
TEST(NewtonSolver, AgreesWithDynamicRelaxationWithinItsTolerance) {
  const TetMesh mesh = indentedBoxMesh();
  const BoundaryConditions bc = indentedBoxLoads(mesh);
  const FeModel model(mesh, {{1, Bimodular::fromYoungPoisson(1800, 900, 0.49), 1.04e-6}});
  Eigen::Matrix3Xd uN, uD;
  const SolveReport rn = solveNewton(model, bc, uN);
  ASSERT_EQ(rn.status, SolveStatus::Converged) << rn.message;
  for (double tol : {0.01, 0.001}) {
    DynamicRelaxationOptions opt;
    opt.tolerance = tol;
    const SolveReport rd = solveDynamicRelaxation(model, bc, uD, opt);
    ASSERT_EQ(rd.status, SolveStatus::Converged) << rd.message;
    const double err = (uD - uN).colwise().norm().maxCoeff();
    std::printf("DR tol %.3g mm: actual max nodal error %.2e mm, estimate %.2e mm, %d steps; Newton %d iterations\n",
                tol, err, rd.errorEstimate, rd.iterations, rn.iterations);
    EXPECT_LT(err, tol);
  }
}

TEST(NewtonSolver, ElementDrivenToInversionIsReported) {
  const TetMesh mesh = jitteredBox(4, 2.0);
  const int node = 2 + 5 * (2 + 5 * 2);
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.45), 1e-6}});
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if ((mesh.X.col(n).array() < 1e-9).any() || (mesh.X.col(n).array() > 8 - 1e-9).any()) bc.fixedNodes.push_back(n);
  bc.prescribed.push_back({node, Eigen::Vector3d(6.0, 0, 0), {true, true, true}});
  Eigen::Matrix3Xd u;
  const SolveReport rep = solveNewton(model, bc, u);
  EXPECT_EQ(rep.status, SolveStatus::InvertedElement) << rep.message;
  EXPECT_GE(rep.invertedElement, 0);
  EXPECT_TRUE(u.allFinite());
  std::printf("%s\n", rep.message.c_str());
}

// A factor predicted above NewtonOptions::maxFactorBytes stops the solve before any
// factorisation, with a status and a message that names the option; the prediction lies
// between the tangent's own nonzeros and a dense lower triangle.
TEST(NewtonSolver, FactorAboveTheMemoryLimitIsRefusedBeforeFactorising) {
#ifndef BRAINSHIFT_HAVE_CHOLMOD
  GTEST_SKIP() << "the prediction is CHOLMOD's symbolic analysis";
#endif
  const TetMesh mesh = jitteredBox(4, 2.0);
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.45), 1e-6}});
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    if (mesh.X(2, n) < 1e-9) bc.fixedNodes.push_back(n);
    if (mesh.X(2, n) > 8 - 1e-9) bc.prescribed.push_back({n, Eigen::Vector3d(0, 0, -0.5), {false, false, true}});
  }
  NewtonOptions o;
  o.linearSolver = NewtonLinearSolver::Direct;  // (Auto would go on to the iterative solver's factor)
  o.maxFactorBytes = 1e3;
  Eigen::Matrix3Xd u;
  const SolveReport rep = solveNewton(model, bc, u, o);
  EXPECT_EQ(rep.status, SolveStatus::OutOfMemory) << rep.message;
  EXPECT_STREQ(toString(rep.status), "OutOfMemory");
  EXPECT_NE(rep.message.find("maxFactorBytes"), std::string::npos) << rep.message;
  EXPECT_TRUE(u.allFinite());
  EXPECT_EQ(u.cwiseAbs().maxCoeff(), 0.0);
  const std::string key = "would take ";
  const std::size_t at = rep.message.find(key);
  ASSERT_NE(at, std::string::npos) << rep.message;
  const double predicted = std::stod(rep.message.substr(at + key.size())) * 1e9;
  const TangentStiffness T(model, resolveBoundaryConditions(model, bc));
  const double n = T.freeCount();
  EXPECT_GE(predicted, 8.0 * static_cast<double>(T.matrix().nonZeros()));
  EXPECT_LE(predicted, 12.0 * n * (n + 1) / 2);
  o.maxFactorBytes = 1e10;
  const SolveReport ok = solveNewton(model, bc, u, o);
  EXPECT_EQ(ok.status, SolveStatus::Converged) << ok.message;
}

namespace {
// The number after `key` in a solver message.
double numberAfter(const std::string& message, const std::string& key) {
  const std::size_t at = message.find(key);
  return at == std::string::npos ? NAN : std::stod(message.substr(at + key.size()));
}
}  // namespace

// The iterative linear solver (CG on K, preconditioned by the Cholesky of its one-ring
// approximation P) gives Newton the direct solver's answer, across a material interface;
// CG does real work (P ≠ K for averaged-pressure tets), P's factor is the smaller one, and
// Auto picks CG for averaged-pressure tets, the direct solver for plain ones (P = K).
TEST(NewtonSolver, IterativeLinearSolverGivesTheDirectAnswer) {
#ifndef BRAINSHIFT_HAVE_CHOLMOD
  GTEST_SKIP() << "the factor sizes are CHOLMOD's symbolic analysis";
#endif
  TetMesh mesh = indentedBoxMesh();
  for (int t = 0; t < mesh.tetCount(); ++t) mesh.labels[t] = mesh.X(0, mesh.tets(0, t)) < 12 ? 1 : 2;
  const BoundaryConditions bc = indentedBoxLoads(mesh);
  const FeModel model(mesh, {{1, Bimodular::fromYoungPoisson(1800, 900, 0.49), 1.04e-6},
                             {2, Ogden::fromYoungPoisson(3000, -4.7, 0.49), 1.04e-6}});
  NewtonOptions od, oi;
  od.linearSolver = NewtonLinearSolver::Direct;
  oi.linearSolver = NewtonLinearSolver::Iterative;
  Eigen::Matrix3Xd ud, ui, ua;
  const SolveReport rd = solveNewton(model, bc, ud, od);
  const SolveReport ri = solveNewton(model, bc, ui, oi);
  std::printf("direct: %s\niterative: %s\n", rd.message.c_str(), ri.message.c_str());
  ASSERT_EQ(rd.status, SolveStatus::Converged) << rd.message;
  ASSERT_EQ(ri.status, SolveStatus::Converged) << ri.message;
  EXPECT_LT((ui - ud).colwise().norm().maxCoeff(), 1e-6);
  EXPECT_GT(ud.colwise().norm().maxCoeff(), 2.9);
  EXPECT_EQ(rd.message.find("conjugate gradients"), std::string::npos) << rd.message;
  const double cgIterations = numberAfter(ri.message, "one-ring approximation: ");
  const double cgSolves = numberAfter(ri.message, "iterations over ");
  EXPECT_GT(cgIterations, 3 * cgSolves) << ri.message;
  // Eisenstat–Walker costs at most an iteration or two; no correction ran into the cap.
  EXPECT_LE(ri.iterations, rd.iterations + 2);
  EXPECT_NE(ri.message.find(" 0 stopped at maxCgIterations"), std::string::npos) << ri.message;
  const double directBytes = 1e9 * numberAfter(rd.message, ", factor "), iterativeBytes = 1e9 * numberAfter(ri.message, ", factor ");
  ASSERT_LT(iterativeBytes, directBytes);
  NewtonOptions oa;  // Auto, with room for P's factor only
  oa.maxFactorBytes = std::sqrt(iterativeBytes * directBytes);
  const SolveReport ra = solveNewton(model, bc, ua, oa);
  ASSERT_EQ(ra.status, SolveStatus::Converged) << ra.message;
  EXPECT_NE(ra.message.find("conjugate gradients"), std::string::npos) << ra.message;
  EXPECT_LT((ua - ud).colwise().norm().maxCoeff(), 1e-6);
  const FeModel plain(mesh, model.regions(), {TetFormulation::Linear, 0});
  const SolveReport rp = solveNewton(plain, bc, ua);
  ASSERT_EQ(rp.status, SolveStatus::Converged) << rp.message;
  EXPECT_EQ(rp.message.find("conjugate gradients"), std::string::npos) << rp.message;
}
