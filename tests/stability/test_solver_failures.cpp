// Failure modes of the solver API: a step far above the critical one ends Diverged with a
// finite state; conflicting or missing constraints are InputErrors naming the node.
#include <gtest/gtest.h>

#include <functional>

#include "../fem/uniaxial_block.h"
#include "core/error.h"
#include "fem/explicit_dynamics.h"
#include "stability_util.h"

using namespace brainshift;
using namespace brainshift::stability;

namespace {
constexpr double kRho = 1e-3;  // g/mm³

// Runs `f`, expecting an InputError whose message contains every fragment.
void expectInputError(const std::function<void()>& f, const std::vector<std::string>& fragments, const char* what) {
  try {
    f();
    ADD_FAILURE() << what << ": no InputError";
  } catch (const InputError& e) {
    for (const auto& s : fragments) EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << what << ": " << e.what();
  }
}

// Every solver entry point on (model, bc).
std::vector<std::pair<const char*, std::function<void(const FeModel&, const BoundaryConditions&)>>> solvers() {
  return {{"resolveBoundaryConditions", [](const FeModel& m, const BoundaryConditions& bc) { resolveBoundaryConditions(m, bc); }},
          {"dynamic relaxation", [](const FeModel& m, const BoundaryConditions& bc) {
             Eigen::Matrix3Xd u;
             solveDynamicRelaxation(m, bc, u);
           }},
          {"Newton", [](const FeModel& m, const BoundaryConditions& bc) {
             Eigen::Matrix3Xd u;
             solveNewton(m, bc, u);
           }},
          {"explicit", [](const FeModel& m, const BoundaryConditions& bc) {
             Eigen::Matrix3Xd u;
             ExplicitDynamicsOptions o;
             o.endTime = 1e-3;
             solveExplicitDynamics(m, bc, u, o);
           }}};
}
}  // namespace

// timeStepScale = 10 on the hard models (ν = 0.4999; Ogden α = −4.7 at 40 % compression):
// Diverged, u finite and bounded by the imposed displacement's order. (The step comes from
// λmax, raised by back-offs up to the rigorous bound; with stiffness-scaled masses λmax is
// estimated at ≤ 0.08 of that bound for both models, and ×3 stays stable.)
TEST(SupercriticalStep, DynamicRelaxationIsDivergedWithAFiniteState) {
  for (const auto& [name, mat, stretch] :
       std::vector<std::tuple<const char*, Material, double>>{{"nu 0.4999", NeoHookean::fromYoungPoisson(3000, 0.4999), 0.8},
                                                             {"Ogden -4.7", Ogden::fromYoungPoisson(3000, -4.7, 0.49), 0.6}}) {
    const test::UniaxialBlock b = test::uniaxialBlock(3, 10.0, stretch);
    const FeModel model(b.mesh, {{1, mat, kRho}});
    DynamicRelaxationOptions o;
    o.timeStepScale = 10;
    Eigen::Matrix3Xd u;
    const SolveReport r = solveDynamicRelaxation(model, b.bc, u, o);
    std::printf("%s, time step x10: %s after %d steps; min J %g, residual %g uN, error estimate %g mm\n", name,
                toString(r.status), r.iterations, r.minJ, r.residual, r.errorEstimate);
    EXPECT_EQ(r.status, SolveStatus::Diverged) << name << ": " << r.message;
    EXPECT_TRUE(u.allFinite()) << name;
    EXPECT_LT(u.cwiseAbs().maxCoeff(), 10.0) << name;  // a checkpoint, not the blown-up state
    EXPECT_TRUE(std::isfinite(r.minJ) && std::isfinite(r.residual)) << name;
    EXPECT_FALSE(std::isnan(r.errorEstimate)) << name;  // +inf = no estimate yet (diverged during the ramp)
  }
}

// Explicit dynamics at 3× the stable-step estimate (itself below the critical step):
// Diverged before the end time, with u, v and every history sample finite.
TEST(SupercriticalStep, ExplicitDynamicsIsDivergedWithAFiniteState) {
  const test::UniaxialBlock b = test::uniaxialBlock(3, 10.0, 0.8);
  const FeModel model(b.mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.49), kRho}});
  const double dtStable = stableTimeStep(model, Eigen::Matrix3Xd::Zero(3, model.nodeCount()));
  ExplicitDynamicsOptions o;
  o.timeStep = 3 * dtStable;
  o.endTime = 2000 * dtStable;
  o.displacementHistory.rampTime = o.endTime;  // smooth: only the step size can blow it up
  o.history.enabled = true;
  o.history.trackedNodes = b.top;
  Eigen::Matrix3Xd u;
  const ExplicitDynamicsResult r = solveExplicitDynamics(model, b.bc, u, o);
  std::printf("explicit at 3x the stable step (%.3g s): %s at t = %.3g s (%d steps)\n", dtStable,
              toString(r.report.status), r.time, r.report.iterations);
  EXPECT_EQ(r.report.status, SolveStatus::Diverged) << r.report.message;
  EXPECT_LT(r.time, o.endTime);
  EXPECT_TRUE(u.allFinite());
  EXPECT_TRUE(r.velocity.allFinite());
  for (const auto& s : r.history) {
    EXPECT_TRUE(std::isfinite(s.time) && s.reaction.allFinite() && std::isfinite(s.kinetic) && s.tracked.allFinite());
  }
  // the same at the stable step reaches the end time
  o.timeStep = 0;
  const ExplicitDynamicsResult ok = solveExplicitDynamics(model, b.bc, u, o);
  EXPECT_EQ(ok.report.status, SolveStatus::Converged) << ok.report.message;
}

// A node both fixed and prescribed (and one prescribed twice): every entry point refuses
// with an InputError naming the node.
TEST(ConflictingConstraints, ApiNamesTheNode) {
  const TetMesh mesh = boxMesh({});
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.45), kRho}});
  BoundaryConditions both;
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if (mesh.X(2, n) < 1e-9) both.fixedNodes.push_back(n);
  const int node = both.fixedNodes[3];
  both.prescribed.push_back({node, Eigen::Vector3d(0, 0, 1), {true, true, true}});
  BoundaryConditions twice;
  twice.fixedNodes = {0};
  twice.prescribed = {{7, Eigen::Vector3d(1, 0, 0), {true, false, false}}, {7, Eigen::Vector3d(0, 1, 0), {false, true, false}}};
  for (const auto& [name, solve] : solvers()) {
    expectInputError([&] { solve(model, both); }, {"node " + std::to_string(node), "both fixed and prescribed"}, name);
    expectInputError([&] { solve(model, twice); }, {"node 7", "prescribed twice"}, name);
  }
}

// No constraint at all: the static solvers refuse with an InputError (rigid-body modes)
// rather than drifting or producing NaN.
TEST(FreeFloatingBody, StaticSolversRefuseWithAClearError) {
  const TetMesh mesh = boxMesh({});
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.45), kRho}});
  BoundaryConditions bc;
  bc.gravity = Eigen::Vector3d(0, 0, -9810);
  bc.forces.push_back({5, Eigen::Vector3d(10, 0, 0)});
  for (const auto& [name, solve] : solvers())
    if (std::string(name) != "explicit")
      expectInputError([&] { solve(model, bc); }, {"no fixed or prescribed node", "rigid-body"}, name);
}

// Explicit dynamics is well posed without constraints (the API accepts it): a free body
// under constant gravity falls rigidly, u = ½ g t², with no strain.
TEST(FreeFloatingBody, ExplicitDynamicsFallsFreely) {
  const TetMesh mesh = boxMesh({});
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.45), kRho}});
  BoundaryConditions bc;
  bc.gravity = Eigen::Vector3d(0, 0, -9810);
  ExplicitDynamicsOptions o;
  o.endTime = 0.1;
  o.loadHistory.shape = TimeHistory::Shape::Constant;
  Eigen::Matrix3Xd u;
  const ExplicitDynamicsResult r = solveExplicitDynamics(model, bc, u, o);
  ASSERT_EQ(r.report.status, SolveStatus::Converged) << r.report.message;
  const double exact = -0.5 * 9810 * r.time * r.time;
  std::printf("free fall: u_z %.4f mm at t = %.3f s, closed form %.4f mm (%d steps)\n", u(2, 0), r.time, exact,
              r.report.iterations);
  EXPECT_NEAR(u.row(2).mean() / exact, 1.0, 0.01);
  EXPECT_LT((u.row(2).array() - u(2, 0)).abs().maxCoeff(), 1e-9 * std::abs(exact));  // rigid
  EXPECT_LT(u.topRows(2).cwiseAbs().maxCoeff(), 1e-9 * std::abs(exact));
  EXPECT_NEAR(r.report.minJ, 1.0, 1e-9);
}
