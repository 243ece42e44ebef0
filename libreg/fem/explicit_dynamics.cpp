#include "fem/explicit_dynamics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/stopwatch.h"
#include "fem/dynamic_relaxation.h"
#include "fem/fe_model_data.h"
#include "fem/viscoelastic_state.h"

namespace brainshift {

namespace {

constexpr int kUnstableSteps = 10;  // consecutive growing, sign-alternating increments = instability

bool hasViscoelastic(const FeModel& m) {
  for (const auto& r : m.regions())
    if (std::holds_alternative<OgdenViscoelastic>(r.material)) return true;
  return false;
}

// The same model with viscoelastic regions at their instantaneous (stiffest) response: the
// stable step must hold for the short-time moduli, not the relaxed ones FeModel uses.
std::optional<FeModel> instantaneousModel(const FeModel& m) {
  if (!hasViscoelastic(m)) return std::nullopt;
  TetMesh mesh;
  mesh.X = m.referencePositions().leftCols(m.vertexCount());
  mesh.tets.resize(4, m.elementCount());
  mesh.labels.resize(m.elementCount());
  for (int e = 0; e < m.elementCount(); ++e) {
    mesh.tets.col(e) = m.elementNodes(e).head<4>();
    mesh.labels[e] = m.regions()[m.elementRegion(e)].label;
  }
  std::vector<RegionMaterial> regions = m.regions();
  for (auto& r : regions)
    if (const auto* v = std::get_if<OgdenViscoelastic>(&r.material)) r.material = v->elastic;
  FeModelOptions o;
  o.formulation = m.formulation();
  o.threads = m.data().threads;
  return FeModel(mesh, regions, o);
}

double stableStep(const FeModel& bounded, const Eigen::Matrix3Xd& u, double massScale, Eigen::VectorXd& beta) {
  bounded.stiffnessBound(u, beta);
  double lmax = 0;
  for (int e = 0; e < bounded.elementCount(); ++e)
    lmax = std::max(lmax, beta[e] / (bounded.regions()[bounded.elementRegion(e)].density * massScale));
  return lmax > 0 && std::isfinite(lmax) ? 2.0 / std::sqrt(lmax) : 0.0;
}

void checkOptions(const FeModel& model, const ExplicitDynamicsOptions& o) {
  auto bad = [](const std::string& what) { throw InputError("explicit dynamics: " + what); };
  if (!(o.endTime > 0) || !std::isfinite(o.endTime)) bad("endTime must be > 0 s");
  if (!(o.damping >= 0) || !std::isfinite(o.damping)) bad("damping must be >= 0 1/s");
  if (!(o.safetyFactor > 0 && o.safetyFactor <= 1)) bad("safetyFactor must be in (0, 1]");
  if (!(o.timeStep >= 0)) bad("timeStep must be >= 0 s");
  if (!(o.massScale > 0) || !std::isfinite(o.massScale)) bad("massScale must be > 0");
  if (o.recheckInterval < 1) bad("recheckInterval must be >= 1");
  const int N = model.nodeCount();
  if (o.initialDisplacement.size() && (o.initialDisplacement.cols() != N || !o.initialDisplacement.allFinite()))
    bad("initialDisplacement must be finite and 3 x " + std::to_string(N));
  if (o.initialVelocity.size() && (o.initialVelocity.cols() != N || !o.initialVelocity.allFinite()))
    bad("initialVelocity must be finite and 3 x " + std::to_string(N));
  for (int n : o.reactionNodes)
    if (n < 0 || n >= N) bad("reaction node " + std::to_string(n) + " is out of range");
  for (int n : o.history.trackedNodes)
    if (n < 0 || n >= N) bad("tracked node " + std::to_string(n) + " is out of range");
}
// Throws InputError when endTime / dt (the first stable step) exceeds the step budget: such
// a run would step for hours and then stop with MaxIterations anyway.
void refuseOverBudget(const ExplicitDynamicsOptions& o, double dt) {
  const double predicted = o.endTime / dt;
  if (!(predicted > static_cast<double>(o.maxSteps))) return;
  std::ostringstream m;
  m.precision(3);
  m << "explicit dynamics: the duration (endTime; scene solver.duration_s) of " << o.endTime
    << " s needs " << (std::isfinite(predicted) ? "about " : "more than ") << std::min(predicted, 1e308)
    << " steps of the stable step " << dt << " s, more than the step budget of "
    << o.maxSteps << " (maxSteps; scene solver.max_iterations): shorten the duration or raise the mass scaling";
  throw InputError(m.str());
}

}  // namespace

double TimeHistory::value(double t) const {
  if (shape == Shape::Constant || !(rampTime > 0)) return t >= 0 ? 1.0 : 0.0;
  if (shape == Shape::LinearRamp) return std::clamp(t / rampTime, 0.0, 1.0);
  return smoothRamp(t / rampTime);
}

double stableTimeStep(const FeModel& model, const Eigen::Matrix3Xd& u, double massScale) {
  const std::optional<FeModel> inst = instantaneousModel(model);
  Eigen::VectorXd beta;
  return stableStep(inst ? *inst : model, u, massScale, beta);
}

ExplicitDynamicsResult solveExplicitDynamics(const FeModel& model, const BoundaryConditions& bc, Eigen::Matrix3Xd& u,
                                             const ExplicitDynamicsOptions& opt) {
  const auto tStart = Clock::now();
  checkOptions(model, opt);
  ExplicitDynamicsResult res;
  SolveReport& rep = res.report;
  const int N = model.nodeCount(), ndof = 3 * N;
  // resolveBoundaryConditions insists on a constrained DOF (static solves); dynamics does not.
  DofConstraints dofs;
  if (bc.fixedNodes.empty() && bc.prescribed.empty()) {
    BoundaryConditions b = bc;
    b.fixedNodes.push_back(0);
    dofs = resolveBoundaryConditions(model, b);
    dofs.constrained.col(0).setConstant(false);
    dofs.constrainedDofs.clear();
  } else {
    dofs = resolveBoundaryConditions(model, bc);
  }
  const Eigen::Matrix3Xd& X = model.referencePositions();
  const double extent = (X.rowwise().maxCoeff() - X.rowwise().minCoeff()).norm();
  const Eigen::VectorXd mass = model.lumpedMass() * opt.massScale;
  const int threads = model.data().threads;

  // Reaction nodes: the prescribed nodes that move, unless given.
  std::vector<int> reactionDofs;
  {
    std::vector<char> isReaction(static_cast<std::size_t>(N), 0);
    if (!opt.reactionNodes.empty()) {
      for (int n : opt.reactionNodes) isReaction[n] = 1;
    } else {
      for (const auto& p : bc.prescribed)
        if (!p.u.isZero(0)) isReaction[p.node] = 1;
    }
    for (int i : dofs.constrainedDofs)
      if (isReaction[i / 3]) reactionDofs.push_back(i);
  }

  // Stable step (instantaneous moduli for viscoelastic regions).
  const std::optional<FeModel> inst = instantaneousModel(model);
  const FeModel& bounded = inst ? *inst : model;
  Eigen::VectorXd beta;
  auto prescribedAt = [&](double t, Eigen::Matrix3Xd& x) {
    const double h = opt.displacementHistory.value(t);
    for (int i : dofs.constrainedDofs) x.data()[i] = h * dofs.value.data()[i];
  };

  u = opt.initialDisplacement.size() ? opt.initialDisplacement : Eigen::Matrix3Xd::Zero(3, N);
  prescribedAt(0.0, u);
  Eigen::Matrix3Xd vHalf = opt.initialVelocity.size() ? opt.initialVelocity : Eigen::Matrix3Xd::Zero(3, N);
  for (int i : dofs.constrainedDofs) vHalf.data()[i] = 0;
  const Eigen::Matrix3Xd v0 = vHalf;
  double dt = opt.timeStep > 0 ? opt.timeStep : opt.safetyFactor * stableStep(bounded, u, opt.massScale, beta);
  if (!(dt > 0)) throw InputError("explicit dynamics: could not estimate a stable time step (zero stiffness?)");
  refuseOverBudget(opt, dt);
  res.initialTimeStep = res.minTimeStep = dt;

  ViscoelasticState visco = makeViscoelasticState(model);
  ForceWorkspace ws = model.makeWorkspace();
  Eigen::Matrix3Xd f(3, N), uNew(3, N), vNew(3, N), du(3, N);
  auto internalForce = [&](const Eigen::Matrix3Xd& x, double step) {
    const ForceCheck c = model.internalForce(x, f, ws);
    addViscousOverstress(model, visco, x, step, f);
    return c;
  };
  ForceCheck chk = internalForce(u, dt);
  if (chk.invertedElement >= 0) {
    throw InputError("explicit dynamics: initialDisplacement inverts element " + std::to_string(chk.invertedElement));
  }
  commitViscoelasticState(model, visco, u, dt);
  rep.timings.push_back({"setup", secondsSince(tStart)});
  const auto tRun = Clock::now();

  double t = 0, dtPrev = 0, nextSample = 0;
  long long step = 0;
  SolveStatus status = SolveStatus::Converged;
  auto sample = [&](double time, const Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& v, double hL,
                    const Eigen::Matrix3Xd& accel) {
    ExplicitSample s;
    s.time = time;
    s.timeStep = dt;
    for (int i : reactionDofs)
      s.reaction[i % 3] += f.data()[i] - hL * dofs.load.data()[i] + mass[i / 3] * accel.data()[i];
    s.kinetic = 0.5 * (v.colwise().squaredNorm().transpose().array() * mass.array()).sum();
    if (opt.history.energy) s.strain = model.strainEnergy(x);
    s.tracked.resize(3, static_cast<Eigen::Index>(opt.history.trackedNodes.size()));
    for (std::size_t k = 0; k < opt.history.trackedNodes.size(); ++k)
      s.tracked.col(static_cast<Eigen::Index>(k)) = x.col(opt.history.trackedNodes[k]);
    res.history.push_back(std::move(s));
  };
  const double eps = 1e-12 * opt.endTime;
  // Instability detector: above the critical step the highest mode grows with alternating
  // sign, so consecutive increments point in opposite directions and keep growing.
  Eigen::Matrix3Xd duPrev = Eigen::Matrix3Xd::Zero(3, N);
  double duPrevMax = 0, growthStart = 0;
  int growing = 0;
  while (t < opt.endTime - eps) {
    if (step >= opt.maxSteps) {
      status = SolveStatus::MaxIterations;
      break;
    }
    // Stable-step re-check at the current deformation (shrink only: a step that grows back
    // would need the bound to be re-proved for every later state as well).
    if (opt.timeStep <= 0 && step > 0 && step % opt.recheckInterval == 0) {
      const double stable = opt.safetyFactor * stableStep(bounded, u, opt.massScale, beta);
      if (stable > 0 && stable < dt) {
        if (opt.verbose) std::fprintf(stderr, "explicit: t=%.6g s, step reduced %.4g -> %.4g s\n", t, dt, stable);
        dt = stable;
      }
    }
    const double h = std::min(dt, opt.endTime - t);
    const double dtMid = step == 0 ? 0.5 * h : 0.5 * (dtPrev + h);  // v^(n−½) → v^(n+½) spans dtMid
    const double hL = opt.loadHistory.value(t);
    const double c = 0.5 * opt.damping * dtMid;
    // free DOFs: damped central difference; constrained DOFs: follow their history
    prescribedAt(t + h, uNew);
    for (int i = 0; i < ndof; ++i) {
      if (dofs.constrained.data()[i]) {
        vNew.data()[i] = (uNew.data()[i] - u.data()[i]) / h;
      } else {
        const double a = (hL * dofs.load.data()[i] - f.data()[i]) / mass[i / 3];
        vNew.data()[i] = ((1 - c) * vHalf.data()[i] + dtMid * a) / (1 + c);
        uNew.data()[i] = u.data()[i] + h * vNew.data()[i];
      }
    }
    if (opt.contact.surface) {
      du = uNew - u;
      const int corrected = enforceContact(opt.contact, X, uNew, du, threads);
      if (corrected) vNew = du / h;
    }
    // sample state n (its velocity is the mean of the half steps around it)
    if (opt.history.enabled && t >= nextSample - eps) {
      const Eigen::Matrix3Xd accel = (vNew - vHalf) / dtMid;
      sample(t, u, step == 0 ? v0 : Eigen::Matrix3Xd(0.5 * (vHalf + vNew)), hL, accel);
      nextSample = opt.history.interval > 0 ? nextSample + opt.history.interval : t;
      while (opt.history.interval > 0 && nextSample <= t) nextSample += opt.history.interval;
    }
    const double umax = uNew.cwiseAbs().maxCoeff();
    du = uNew - u;
    const double duMax = du.cwiseAbs().maxCoeff();
    if ((du.array() * duPrev.array()).sum() < 0 && duMax > duPrevMax) {
      if (growing++ == 0) growthStart = duPrevMax;
    } else {
      growing = 0;
    }
    duPrev.swap(du);
    duPrevMax = duMax;
    const bool unstable = growing >= kUnstableSteps && duMax > 10 * growthStart;
    if (!uNew.allFinite() || !(umax <= opt.explodeFactor * extent) || unstable) {
      status = SolveStatus::Diverged;
      break;
    }
    chk = internalForce(uNew, h);
    if (chk.invertedElement >= 0) {
      // an inversion in the middle of an alternating blow-up is the instability's symptom
      status = growing >= 3 ? SolveStatus::Diverged : SolveStatus::InvertedElement;
      if (status == SolveStatus::InvertedElement) rep.invertedElement = chk.invertedElement;
      break;
    }
    if (!f.allFinite()) {
      status = SolveStatus::Diverged;
      break;
    }
    commitViscoelasticState(model, visco, uNew, h);
    u.swap(uNew);
    vHalf.swap(vNew);
    t += h;
    dtPrev = h;
    ++step;
    res.minTimeStep = std::min(res.minTimeStep, dt);  // not the shortened last step
  }
  if (status != SolveStatus::Converged) internalForce(u, std::max(dtPrev, dt));  // f at the returned state
  if (status == SolveStatus::Converged && opt.history.enabled) {
    const Eigen::Matrix3Xd zero = Eigen::Matrix3Xd::Zero(3, N);
    sample(t, u, vHalf, opt.loadHistory.value(t), zero);
  }
  res.time = t;
  res.velocity = vHalf;
  rep.status = status;
  rep.iterations = static_cast<int>(std::min<long long>(step, INT32_MAX));
  rep.minJ = model.internalForce(u, f, ws).minJ;
  rep.residual = maxFreeResidual(dofs, opt.loadHistory.value(t), f);
  if (rep.invertedElement >= 0) rep.invertedPosition = model.referenceCentroid(rep.invertedElement);
  rep.timings.push_back({"integrate", secondsSince(tRun)});
  std::ostringstream os;
  os << "explicit dynamics: " << toString(status) << " at t = " << t << " s of " << opt.endTime << " s after " << step
     << " steps (dt " << res.minTimeStep << ".." << res.initialTimeStep << " s), min J " << rep.minJ;
  rep.message = os.str();
  if (opt.verbose) std::fprintf(stderr, "%s\n", rep.message.c_str());
  return res;
}

}  // namespace brainshift
