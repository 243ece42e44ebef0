// Explicit dynamics: closed-form oscillation, damping and stability of a one-DOF tet;
// viscoelastic relaxation and loading-rate dependence of a block against the Prony series
// and the static (relaxed / instantaneous) solutions.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "fem/explicit_dynamics.h"
#include "fem/newton_solver.h"
#include "uniaxial_block.h"

using namespace brainshift;
using namespace brainshift::test;

namespace {
constexpr double kRho = 1e-3;  // g/mm³ = 1000 kg/m³

// Right tet (0, h e_x, h e_y, h e_z) with nodes 0-2 fixed and node 3 free along z only: a
// single DOF with k = V0 (λ+2μ) (∂N3/∂z)² = V0 (λ+2μ)/h², m = ρ V0/4, so ω² = 4(λ+2μ)/(ρ h²).
struct OneDof {
  TetMesh mesh;
  BoundaryConditions bc;
  LinearElastic mat = LinearElastic::fromYoungPoisson(3000, 0.3);
  double h = 10;
  double omega() const { return std::sqrt(4 * smallStrainModuli(mat).pWave() / (kRho * h * h)); }
  OneDof() {
    mesh.X.resize(3, 4);
    mesh.X << 0, h, 0, 0, 0, 0, h, 0, 0, 0, 0, h;
    mesh.tets.resize(4, 1);
    mesh.tets << 0, 1, 2, 3;
    mesh.labels = Eigen::VectorXi::Ones(1);
    bc.fixedNodes = {0, 1, 2};
    bc.prescribed.push_back({3, Eigen::Vector3d::Zero(), {true, true, false}});
  }
  FeModel model() const { return FeModel(mesh, {{1, mat, kRho}}, {TetFormulation::Linear, 1}); }
};

ExplicitDynamicsOptions oneDofOptions(const OneDof& s, double amplitude, double dt, double periods) {
  ExplicitDynamicsOptions o;
  o.timeStep = dt;
  o.endTime = periods * 2 * M_PI / s.omega();
  o.initialDisplacement = Eigen::Matrix3Xd::Zero(3, 4);
  o.initialDisplacement(2, 3) = amplitude;
  o.history.enabled = true;
  o.history.energy = true;
  o.history.trackedNodes = {3};
  return o;
}

// Times of the downward zero crossings of z(t) (linear interpolation between samples).
std::vector<double> downCrossings(const std::vector<ExplicitSample>& h) {
  std::vector<double> t;
  for (std::size_t i = 1; i < h.size(); ++i) {
    const double a = h[i - 1].tracked(2, 0), b = h[i].tracked(2, 0);
    if (a > 0 && b <= 0) t.push_back(h[i - 1].time + (h[i].time - h[i - 1].time) * a / (a - b));
  }
  return t;
}
}  // namespace

TEST(ExplicitDynamics, UndampedOscillationHasTheClosedFormPeriodAndConservesEnergy) {
  const OneDof s;
  const FeModel model = s.model();
  const double w = s.omega(), T = 2 * M_PI / w;
  // the automatic step is below the exact critical step 2/ω (the element bound is rigorous)
  const double auto_dt = stableTimeStep(model, Eigen::Matrix3Xd::Zero(3, 4));
  EXPECT_LE(auto_dt, 2 / w * (1 + 1e-12));
  EXPECT_GT(auto_dt, 0.3 * 2 / w) << "bound far too conservative";
  Eigen::Matrix3Xd u;
  const ExplicitDynamicsResult r = solveExplicitDynamics(model, s.bc, u, oneDofOptions(s, 0.01, 0.1 / w, 6));
  ASSERT_EQ(r.report.status, SolveStatus::Converged) << r.report.message;
  const std::vector<double> tc = downCrossings(r.history);
  ASSERT_GE(tc.size(), 5u);
  const double period = (tc.back() - tc.front()) / static_cast<double>(tc.size() - 1);
  const double E0 = r.history.front().kinetic + r.history.front().strain;
  double drift = 0;
  for (const auto& x : r.history) drift = std::max(drift, std::abs(x.kinetic + x.strain - E0) / E0);
  std::printf("one-DOF tet: period %.6f s vs closed form %.6f s (%.3f %%), energy drift %.3f %%, auto dt %.3g = %.3f x 2/w\n",
              period, T, 100 * (period / T - 1), 100 * drift, auto_dt, auto_dt * w / 2);
  EXPECT_NEAR(period / T, 1.0, 0.01);
  EXPECT_LT(drift, 0.005);
}

TEST(ExplicitDynamics, MassProportionalDampingDecaysAtTheClosedFormRate) {
  const OneDof s;
  const FeModel model = s.model();
  const double w = s.omega();
  ExplicitDynamicsOptions o = oneDofOptions(s, 0.01, 0.05 / w, 6);
  o.damping = 0.1 * w;  // a: amplitude ∝ e^(−a t/2)
  Eigen::Matrix3Xd u;
  const ExplicitDynamicsResult r = solveExplicitDynamics(model, s.bc, u, o);
  ASSERT_EQ(r.report.status, SolveStatus::Converged) << r.report.message;
  // successive positive peaks, one damped period apart, shrink by exactly e^(−a T_d/2)
  std::vector<std::pair<double, double>> peaks;
  for (std::size_t i = 1; i + 1 < r.history.size(); ++i) {
    const double z = r.history[i].tracked(2, 0);
    if (z > 0 && z >= r.history[i - 1].tracked(2, 0) && z > r.history[i + 1].tracked(2, 0))
      peaks.push_back({r.history[i].time, z});
  }
  ASSERT_GE(peaks.size(), 4u);
  const double rate = -2 * std::log(peaks.back().second / peaks.front().second) / (peaks.back().first - peaks.front().first);
  std::printf("damping a = %.4g 1/s: measured decay rate 2·ln(A0/Ak)/t = %.4g 1/s (%.3f %%)\n", o.damping, rate,
              100 * (rate / o.damping - 1));
  EXPECT_NEAR(rate / o.damping, 1.0, 0.01);
}

TEST(ExplicitDynamics, StepAboveCriticalIsDivergedWithAFiniteState) {
  const OneDof s;
  const FeModel model = s.model();
  const double w = s.omega();
  Eigen::Matrix3Xd u;
  ExplicitDynamicsResult r = solveExplicitDynamics(model, s.bc, u, oneDofOptions(s, 1e-6 * s.h, 1.1 * 2 / w, 50));
  EXPECT_EQ(r.report.status, SolveStatus::Diverged) << r.report.message;
  EXPECT_TRUE(u.allFinite());
  EXPECT_LT(r.time, 50 * 2 * M_PI / w);
  // just below the critical step it stays bounded
  r = solveExplicitDynamics(model, s.bc, u, oneDofOptions(s, 1e-3 * s.h, 0.9 * 2 / w, 50));
  EXPECT_EQ(r.report.status, SolveStatus::Converged) << r.report.message;
  EXPECT_LT(u.cwiseAbs().maxCoeff(), 1e-3 * s.h / std::sqrt(1 - 0.81) * 1.01);  // |u| ≤ A/√(1 − (ωΔt/2)²)
}

// A duration needing more steps of the first stable step than the budget is refused before
// stepping (1e308 s would step until the budget runs out), naming the duration and the budget.
TEST(ExplicitDynamics, DurationBeyondTheStepBudgetIsRefusedUpFront) {
  const OneDof s;
  const FeModel model = s.model();
  const double w = s.omega();
  Eigen::Matrix3Xd u;
  ExplicitDynamicsOptions o = oneDofOptions(s, 1e-3 * s.h, 1.0 / w, 1);  // 2π ≈ 6.3 steps
  o.endTime = 1e308;
  try {
    solveExplicitDynamics(model, s.bc, u, o);
    ADD_FAILURE() << "endTime 1e308 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("duration (endTime; scene solver.duration_s) of 1e+308 s"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("step budget of 100000000"), std::string::npos) << e.what();
  }
  o = oneDofOptions(s, 1e-3 * s.h, 1.0 / w, 1);
  o.maxSteps = 5;
  EXPECT_THROW(solveExplicitDynamics(model, s.bc, u, o), InputError);
  o.maxSteps = 7;
  EXPECT_EQ(solveExplicitDynamics(model, s.bc, u, o).report.status, SolveStatus::Converged);
}

namespace {
// Relaxed and instantaneous static nominal stress of the block (Newton), Pa.
double staticStress(const UniaxialBlock& b, const Material& m) {
  const FeModel model(b.mesh, {{1, m, kRho}});
  Eigen::Matrix3Xd u;
  EXPECT_TRUE(solveNewton(model, b.bc, u).converged());
  return topNominalStress(model, b, u);
}

// ∫₀^tr e^(−(t−s)/τ) h'(s) ds for the smooth ramp h(s) = s(s/tr) (Simpson, fine grid).
double rampKernel(double t, double tr, double tau) {
  const int n = 2000;
  double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = static_cast<double>(i) / n, s = x * tr;
    const double dh = 30 * x * x * (1 - x) * (1 - x) / tr;  // d/ds of 10x³ − 15x⁴ + 6x⁵
    sum += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * std::exp(-(t - s) / tau) * dh;
  }
  return sum * tr / (3.0 * n);
}
}  // namespace

TEST(ExplicitDynamics, ViscoelasticBlockRelaxesAsThePronySeries) {
  const double L = 10, stretch = 1.1, tr = 0.1;
  const UniaxialBlock b = uniaxialBlock(2, L, stretch, 0.0);
  const OgdenViscoelastic mat = OgdenViscoelastic::seedBrain(0.49);
  const FeModel model(b.mesh, {{1, mat, kRho}});
  ExplicitDynamicsOptions o;
  o.endTime = 3.0;
  o.damping = 100;  // kills the ramp's ringing (fundamental ≈ 40 Hz) within ~0.1 s
  o.displacementHistory = {TimeHistory::Shape::SmoothRamp, tr};
  o.history.enabled = true;
  o.history.interval = 0.01;
  o.reactionNodes = b.top;
  Eigen::Matrix3Xd u;
  const ExplicitDynamicsResult r = solveExplicitDynamics(model, b.bc, u, o);
  ASSERT_EQ(r.report.status, SolveStatus::Converged) << r.report.message;
  const double P0 = staticStress(b, mat.elastic);  // instantaneous elastic response at the held stretch
  const double Pinf = staticStress(b, mat.longTerm());
  std::printf("held stretch %.2f: P_inst %.2f Pa, P_relaxed %.2f Pa, %d steps of %.3g s\n", stretch, P0, Pinf,
              r.report.iterations, r.initialTimeStep);
  double worst = 0;
  for (double t : {0.3, 0.6, 1.0, 2.0, 3.0}) {
    const auto it = std::min_element(r.history.begin(), r.history.end(),
                                     [&](const auto& a, const auto& c) { return std::abs(a.time - t) < std::abs(c.time - t); });
    const double P = it->reaction.z() / (L * L);
    double g = mat.gInfinity();
    for (const auto& p : mat.prony) g += p.g * rampKernel(it->time, tr, p.tau);
    const double Ppred = P0 * g;
    std::printf("  t = %.2f s: P = %.2f Pa, Prony prediction %.2f Pa (%.2f %%)\n", it->time, P, Ppred,
                100 * (P / Ppred - 1));
    worst = std::max(worst, std::abs(P / Ppred - 1));
  }
  EXPECT_LT(worst, 0.03);
}

// The seed's loading-speed experiment: unconfined compression of a 13 mm sample at 500, 5
// and 0.005 mm/min. The two slow rates are quasi-static, so they run with mass scaling
// (their lowest period stays ≥ 100× shorter than the loading time); the fast one runs with
// the real mass.
TEST(ExplicitDynamics, LoadingSpeedOrderingOfTheSeed) {
  const double L = 13, strain = 0.2;
  const UniaxialBlock b = uniaxialBlock(2, L, 1 - strain, 0.0);
  const OgdenViscoelastic mat = OgdenViscoelastic::seedBrain(0.49);
  const FeModel model(b.mesh, {{1, mat, kRho}});
  struct Rate {
    double mmPerMin, massScale;
  };
  std::vector<double> P;
  for (const Rate rate : {Rate{500, 1}, Rate{5, 100}, Rate{0.005, 1e8}}) {
    const double v = rate.mmPerMin / 60, T = strain * L / v;
    // lowest axial mode of the (scaled) sample, ω0 ≈ (π/2) c/L with c = √(E/ρ), E = 3μ0
    const double w0 = M_PI / 2 * std::sqrt(3 * 842.0 / (kRho * rate.massScale)) / L;
    ExplicitDynamicsOptions o;
    o.endTime = T;
    o.massScale = rate.massScale;
    o.damping = 0.2 * w0;  // 10 % of critical damping of the lowest mode
    o.displacementHistory = {TimeHistory::Shape::LinearRamp, T};
    o.history.enabled = true;
    o.history.interval = T / 200;
    o.reactionNodes = b.top;
    Eigen::Matrix3Xd u;
    const ExplicitDynamicsResult r = solveExplicitDynamics(model, b.bc, u, o);
    ASSERT_EQ(r.report.status, SolveStatus::Converged) << r.report.message;
    // nominal stress at the final strain, averaged over the last 2 % of the loading (ringing)
    double sum = 0;
    int n = 0;
    for (const auto& s : r.history)
      if (s.time > 0.98 * T) sum += s.reaction.z(), ++n;
    P.push_back(sum / n / (L * L));
    std::printf("%g mm/min (strain rate %.3g 1/s, mass x%g): %d steps, P = %.1f Pa at %.0f %% compression\n",
                rate.mmPerMin, v / L, rate.massScale, r.report.iterations, P.back(), 100 * strain);
  }
  const double Pinf = staticStress(b, mat.longTerm());
  std::printf("fully relaxed static: %.1f Pa; fast/slow %.2f\n", Pinf, P[0] / P[2]);
  EXPECT_LT(P[0], P[1]);  // compression: more negative = stiffer
  EXPECT_LT(P[1], P[2]);
  EXPECT_NEAR(P[2] / Pinf, 1.0, 0.03);  // 0.005 mm/min (τ2 = 50 s ≪ 2600 s ramp) is fully relaxed
}

// Ogden α = −4.7 stiffens sharply in compression: the re-checks shrink the step, the run
// stays stable, and after the ramp the block settles on the static (Newton) solution.
TEST(ExplicitDynamics, StepShrinksAsOgdenBlockCompresses) {
  const double L = 10;
  const UniaxialBlock b = uniaxialBlock(2, L, 0.7, 0.1);
  const Material mat = Ogden::fromYoungPoisson(1200, -4.7, 0.3);
  const FeModel model(b.mesh, {{1, mat, kRho}});
  ExplicitDynamicsOptions o;
  o.endTime = 0.6;
  o.damping = 60;
  o.recheckInterval = 20;
  o.displacementHistory = {TimeHistory::Shape::SmoothRamp, 0.3};
  Eigen::Matrix3Xd u;
  const ExplicitDynamicsResult r = solveExplicitDynamics(model, b.bc, u, o);
  ASSERT_EQ(r.report.status, SolveStatus::Converged) << r.report.message;
  const double finalStable = stableTimeStep(model, u);
  Eigen::Matrix3Xd us;
  ASSERT_TRUE(solveNewton(model, b.bc, us).converged());
  const double P = topNominalStress(model, b, u), Ps = topNominalStress(model, b, us);
  std::printf("30 %% compression: dt %.3g -> %.3g s (stable at the end %.3g s); P %.2f Pa vs static %.2f Pa\n",
              r.initialTimeStep, r.minTimeStep, finalStable, P, Ps);
  EXPECT_LT(r.minTimeStep, 0.8 * r.initialTimeStep);
  EXPECT_LE(r.minTimeStep, o.safetyFactor * finalStable * 1.05);
  EXPECT_NEAR(P / Ps, 1.0, 0.02);
}
