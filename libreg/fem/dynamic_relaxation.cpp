#include "fem/dynamic_relaxation.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <Eigen/Eigenvalues>
#include <sstream>

#include "fem/fe_model_data.h"

namespace brainshift {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Heavy {
  double alpha, beta;
};
Heavy heavyBall(double lmax, double lmin, double dtScale) {
  const double a = std::sqrt(lmax), b = std::sqrt(lmin);
  return {4.0 / ((a + b) * (a + b)) * dtScale * dtScale, ((a - b) / (a + b)) * ((a - b) / (a + b))};
}
// Spectral radius of the heavy-ball step on a mode of eigenvalue λ: the larger root
// modulus of z² − (1 + β − αλ) z + β = 0 (√β when the roots are complex).
double modeRate(const Heavy& hb, double lambda) {
  const double t = 1 + hb.beta - hb.alpha * lambda, disc = t * t - 4 * hb.beta;
  if (disc <= 0) return std::sqrt(hb.beta);
  return 0.5 * (std::abs(t) + std::sqrt(disc));
}

Eigen::Vector3d centroid(const FeModel& m, int e) {
  const Eigen::VectorXi n = m.elementNodes(e);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int a = 0; a < 4; ++a) c += m.referencePositions().col(n[a]);
  return c / 4;
}

// Element connectivity (K × M, mesh order) and reference volumes, read once: nodalMasses
// runs at every re-check that raised a density.
struct ElementTable {
  Eigen::MatrixXi nodes;
  Eigen::VectorXd volume;
};
ElementTable elementTable(const FeModel& m) {
  ElementTable t;
  t.nodes.resize(m.isQuadratic() ? 10 : 4, m.elementCount());
  t.volume.resize(m.elementCount());
  for (int e = 0; e < m.elementCount(); ++e) {
    t.nodes.col(e) = m.elementNodes(e);
    t.volume[e] = m.elementVolume(e);
  }
  return t;
}

// Nodal masses from element densities ρ_e (mesh order).
void nodalMasses(const ElementTable& t, int nodeCount, const Eigen::VectorXd& rho, Eigen::VectorXd& mass) {
  mass.setZero(nodeCount);
  const bool quad = t.nodes.rows() == 10;
  for (Eigen::Index e = 0; e < t.nodes.cols(); ++e) {
    const double me = rho[e] * t.volume[e];
    for (Eigen::Index a = 0; a < t.nodes.rows(); ++a)
      mass[t.nodes(a, e)] += me * (quad ? (a < 4 ? 1.0 / 36.0 : 4.0 / 27.0) : 0.25);
  }
}
// Stiffness-scaled mass floor per node: s · max_c K_(i,c)(i,c) at rest, with s the 99th
// percentile of mass_i / max_c K_ii over nodes with a free DOF (a few outliers — nodes the
// element bounds made very heavy — do not scale every other node up); empty if unusable.
Eigen::VectorXd stiffnessMassFloor(const FeModel& model, const DofConstraints& dofs, const Eigen::VectorXd& mass) {
  const Eigen::Matrix3Xd D = model.restStiffnessDiagonal();
  const Eigen::VectorXd k = D.colwise().maxCoeff().transpose();
  std::vector<double> ratio;
  for (Eigen::Index i = 0; i < k.size(); ++i)
    if (!dofs.constrained.col(i).all() && k[i] > 0 && std::isfinite(k[i])) ratio.push_back(mass[i] / k[i]);
  if (ratio.empty()) return {};
  const auto q = ratio.begin() + static_cast<long>(0.99 * static_cast<double>(ratio.size() - 1));
  std::nth_element(ratio.begin(), q, ratio.end());
  return (*q * k).cwiseMax(0.0);
}

// Largest Rayleigh quotient vᵀKv / vᵀMv seen in `iterations` power iterations of M⁻¹K on
// the free DOFs at u (f0 = f_int(u)); v is the start vector and returns the last iterate;
// side counts the difference directions used so far (kept by the caller).
// K v by one-sided differences, in alternate directions (bi-modular stiffness is one-sided:
// both sides are seen, at one force pass per iteration; both at every iteration cost twice
// the passes for the same estimate: 0.06604 against 0.06605 on the 4.7 mm craniotomy).
double powerIterationLambdaMax(const FeModel& model, const Eigen::Matrix3Xd& u, const Eigen::Matrix3Xd& f0,
                               const Eigen::Matrix3Xd& freeMask, const Eigen::VectorXd& mass, Eigen::Matrix3Xd& v,
                               ForceWorkspace& ws, int iterations, double h, int& side) {
  Eigen::Matrix3Xd up(3, u.cols()), fp(3, u.cols()), Kv(3, u.cols());
  double best = 0;
  for (int it = 0; it < iterations; ++it) {
    v = v.cwiseProduct(freeMask);
    const double vmax = v.cwiseAbs().maxCoeff();
    if (!(vmax > 0) || !std::isfinite(vmax)) break;
    v /= vmax;
    const double eps = 1e-6 * h;
    double vMv = 0;
    for (Eigen::Index i = 0; i < v.cols(); ++i) vMv += mass[i] * v.col(i).squaredNorm();
    const double e = side++ % 2 == 0 ? eps : -eps;  // the parity carries over between calls
    up = u + e * v;
    if (model.internalForce(up, fp, ws).invertedElement >= 0) continue;  // v unchanged: the other side next
    Kv = ((fp - f0) / e).cwiseProduct(freeMask);
    best = std::max(best, v.cwiseProduct(Kv).sum() / vMv);
    for (Eigen::Index i = 0; i < v.cols(); ++i) v.col(i) = Kv.col(i) / mass[i];
  }
  return best;
}

// Contact-curvature mass floor: a contact node pressed with force p onto a surface whose
// tangential curvature is κ = λmax(P ∇²φ P) / |∇φ| (P the tangent projector) gains the
// sliding stiffness p κ (Newton's μ ∇²φ with μ = p / |∇φ|), which the λmax of M⁻¹K does not
// include. Where p κ / m_i exceeds the step's margin above the estimate, (1 − 1/safety) λmax,
// that node's sliding mode is unstable: it flips across the surface's crest every step, a
// bounded 2-cycle no back-off catches. Raises contactMass[i] to 1.2 · p κ / (margin λmax)
// where the mass is below p κ / (margin λmax); f = f_int(u) at this u, s the load factor,
// freeMask the free DOFs. True when a mass was raised.
bool raiseContactMasses(const ContactConstraint& contact, const Eigen::Matrix3Xd& X, const Eigen::Matrix3Xd& u,
                        const Eigen::Matrix3Xd& f, const Eigen::Matrix3Xd& load, const Eigen::Matrix3Xd& freeMask,
                        double s, double lmax, double margin, double h, const Eigen::VectorXd& mass,
                        Eigen::VectorXd& contactMass, int threads) {
  bool raised = false;
  const double delta = 1e-2 * h;  // as Newton's curvature term (unused by a smoothed surface: exact)
  const int nc = static_cast<int>(contact.nodes.size());
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1) reduction(|| : raised)
  for (int kk = 0; kk < nc; ++kk) {
    const std::size_t k = static_cast<std::size_t>(kk);
    const int i = contact.nodes[k];
    const Eigen::Vector3d x = X.col(i) + u.col(i);
    if (!x.allFinite()) continue;
    const SurfaceQuery q = contactQuery(contact, kk, x);
    if (q.signedDistance < -1e-3 * h || !(q.normal.norm() > 0)) continue;  // not touching
    const Eigen::Vector3d n = q.normal.normalized();
    const double p = (s * load.col(i) - f.col(i)).cwiseProduct(freeMask.col(i)).dot(n);  // pushed onto the surface
    if (!(p > 0)) continue;
    const double level = contact.levels.empty() ? 0.0 : contact.levels[k];
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
    const Eigen::Matrix3d H = P * contact.surface->gapHessian(x, level, delta) * P;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(0.5 * (H + H.transpose()), Eigen::EigenvaluesOnly);
    const double need = p * std::max(0.0, es.eigenvalues().maxCoeff()) / q.normal.norm() / (margin * lmax);
    if (std::isfinite(need) && need > mass[i] && need > contactMass[i]) {
      contactMass[i] = 1.2 * need;
      raised = true;
    }
  }
  return raised;
}
}  // namespace

double smoothRamp(double t) {
  if (t <= 0) return 0;
  if (t >= 1) return 1;
  return t * t * t * (10 + t * (-15 + 6 * t));
}

namespace {
// One dynamic-relaxation run (solveDynamicRelaxation); invertedOnRamp: it ended
// InvertedElement during the load ramp.
SolveReport relax(const FeModel& model, const BoundaryConditions& bc, Eigen::Matrix3Xd& u,
                  const DynamicRelaxationOptions& opt, bool& invertedOnRamp) {
  invertedOnRamp = false;
  const auto tStart = Clock::now();
  SolveReport rep;
  const DofConstraints dofs = resolveBoundaryConditions(model, bc);
  const int N = model.nodeCount(), ndof = 3 * N, M = model.elementCount();
  const int threads = model.data().threads;

  // --- setup: fictitious element densities so that λmax(M⁻¹K) ≤ 1 --------------------
  u.setZero(3, N);
  Eigen::VectorXd rho, need;
  // Re-checks re-evaluate the bound only where F moved by more than 0.03 since: the step
  // follows the power-iteration estimate, well below the bound, and a back-off to the
  // rigorous bound evaluates every element again.
  StiffnessBoundCache boundCache;
  const ElementTable elements = elementTable(model);
  model.stiffnessBound(u, rho, boundCache);
  Eigen::VectorXd mass;
  nodalMasses(elements, N, rho, mass);  // element-bound masses (they also set the floor's scale)
  const Eigen::VectorXd massFloor = opt.stiffnessMasses ? stiffnessMassFloor(model, dofs, mass) : Eigen::VectorXd();
  const bool floored = massFloor.size() == mass.size();
  if (floored) mass = mass.cwiseMax(massFloor);
  Eigen::VectorXd contactMass = Eigen::VectorXd::Zero(N);  // raiseContactMasses' floor (0: none)
  auto updateMasses = [&] {  // from the element densities rho, then the floors
    nodalMasses(elements, N, rho, mass);
    if (floored) mass = mass.cwiseMax(massFloor);
    mass = mass.cwiseMax(contactMass);
  };
  double lmax = 1.0;  // λmax(M⁻¹K) ≤ 1 by construction; estimated below
  // Initial lowest-frequency guess: quarter wave over the model's extent L with elements
  // of typical size h, λmin/λmax ≈ (π h / 4L)²; refined from the iterates.
  const Eigen::Matrix3Xd& X = model.referencePositions();
  const double L = (X.rowwise().maxCoeff() - X.rowwise().minCoeff()).maxCoeff();
  std::vector<double> sizes(static_cast<std::size_t>(M));
  for (int e = 0; e < M; ++e) sizes[e] = std::cbrt(6 * std::sqrt(2.0) * model.elementVolume(e));
  std::nth_element(sizes.begin(), sizes.begin() + M / 2, sizes.end());
  const double h = sizes[M / 2] * (model.isQuadratic() ? 0.5 : 1.0);  // typical element size
  const double hMin = *std::min_element(sizes.begin(), sizes.end()) * (model.isQuadratic() ? 0.5 : 1.0);
  // Free-DOF mask and per-DOF inverse mass.
  Eigen::Matrix3Xd freeMask = (!dofs.constrained).cast<double>();
  Eigen::Matrix3Xd du = Eigen::Matrix3Xd::Zero(3, N), f = Eigen::Matrix3Xd::Zero(3, N), fPrev = f;
  Eigen::Matrix3Xd checkpoint = u, lastChecked = u;
  Eigen::VectorXd invMass = mass.cwiseInverse();
  ForceWorkspace ws = model.makeWorkspace();
  std::vector<SurfaceQueryCache> contactCaches(opt.contact.nodes.size());

  const double lminGuess = std::clamp(std::pow(M_PI * h / (4 * L), 2.0), 1e-10, 0.25);  // relative to λmax
  double lmin = lminGuess;
  Heavy hb = heavyBall(lmax, lmin, opt.timeStepScale);
  // λmax estimate at the reference state (f_int(0) = 0), from a deterministic rough start.
  Eigen::Matrix3Xd eigenVector(3, N);
  for (int i = 0; i < N; ++i)
    for (int c = 0; c < 3; ++c) eigenVector(c, i) = ((i * 7 + c * 3) % 11) / 5.0 - 1.0;
  int backoffs = 0;
  int eigenSide = 0;  // powerIterationLambdaMax's alternation of the difference direction
  int contactMassRaises = 0;  // re-checks that raised a contact node's mass
  double lmaxEstimate = 1.0;
  auto estimateLambdaMax = [&](int iterations) {
    if (opt.maxEigenIterations <= 0 || backoffs > 0) return;  // after a back-off: trust only the bound
    model.internalForce(u, f, ws);
    const double estimate =
        powerIterationLambdaMax(model, u, f, freeMask, mass, eigenVector, ws, iterations, hMin, eigenSide);
    if (!(estimate > 0) || !std::isfinite(estimate)) return;  // no usable estimate: keep the current λmax
    lmaxEstimate = estimate;
    lmax = std::clamp(opt.maxEigenSafety * lmaxEstimate, 1e-3, 1.0);
    lmin = std::min(lmin, 0.25 * lmax);
    hb = heavyBall(lmax, lmin, opt.timeStepScale);
  };
  estimateLambdaMax(opt.maxEigenIterations);
  lmin = lminGuess * lmax;
  hb = heavyBall(lmax, lmin, opt.timeStepScale);
  // Ramp: rampPeriods estimated lowest periods, and slow enough that no prescribed node
  // moves more than rampStepFraction of the smallest element per step (the ramp's peak
  // slope is 1.875).
  const double maxPrescribed = dofs.value.cwiseAbs().maxCoeff();
  const int loadSteps =
      opt.loadSteps > 0 ? opt.loadSteps
                        : std::clamp(std::max(static_cast<int>(opt.rampPeriods * 2 * M_PI / std::sqrt(lmin / lmax)),
                                              static_cast<int>(std::ceil(1.875 * maxPrescribed / (opt.rampStepFraction * hMin)))),
                                     50, 20000);
  rep.timings.push_back({"setup", since(tStart)});

  double num = 0, den = 0;       // Rayleigh-quotient accumulators
  int window = 0, below = 0, growth = 0;
  // max|Δu| of the last estimateInterval + 1 steps after the ramp (ring buffer)
  const int Wn = std::max(1, opt.estimateInterval);
  std::vector<double> history(static_cast<std::size_t>(Wn) + 1, 0.0);
  long relaxSteps = 0;
  double err = INFINITY, prevMaxDu = 0;
  double firstBound = 0;  // first finite error bound after the ramp (progress only)
  double shown = 0;       // largest fraction done reported so far
  // max|r| over free, non-contact DOFs / max(|f_ext|, |reaction|): the convergence check's
  // second half (contact DOFs carry the skull's reaction, which r does not include; on a
  // smooth surface their tangential part and the reaction's sign are checked too).
  Eigen::Matrix3Xd balanceMask = freeMask;
  for (int node : opt.contact.nodes) balanceMask.col(node).setZero();
  double relResidual = NAN;
  auto relativeResidual = [&](const Eigen::Matrix3Xd& fi, double s) {
    double r = 0, scale = 0;
    for (int i = 0; i < ndof; ++i) {
      const double load = s * dofs.load.data()[i];
      scale = std::max(scale, std::abs(load));
      if (balanceMask.data()[i] > 0) r = std::max(r, std::abs(load - fi.data()[i]));
      else if (freeMask.data()[i] == 0) scale = std::max(scale, std::abs(fi.data()[i]));
    }
    // On a surface with a continuous normal the reaction is along it: a touching contact
    // node must balance tangentially (and push, not pull), one off the surface entirely.
    // (At a faceted surface's edges the reaction is not along the pseudo-normal.)
    if (opt.contact.surface && opt.contact.surface->continuousNormal()) {
      const Eigen::Matrix3Xd& X0 = model.referencePositions();
      for (std::size_t k = 0; k < opt.contact.nodes.size(); ++k) {
        const int i = opt.contact.nodes[k];
        // fi is f_int at the start of the step, before its increment du
        const Eigen::Vector3d net = (s * dofs.load.col(i) - fi.col(i)).cwiseProduct(freeMask.col(i));
        const SurfaceQuery q = contactQuery(opt.contact, static_cast<int>(k), X0.col(i) + u.col(i) - du.col(i));
        const double pn = q.normal.norm() > 0 ? net.dot(q.normal.normalized()) : 0.0;
        const bool pressed = q.signedDistance >= -1e-3 * h && pn > 0;
        if (pressed) scale = std::max(scale, pn);
        r = std::max(r, pressed ? (net - pn * q.normal.normalized()).cwiseAbs().maxCoeff() : net.cwiseAbs().maxCoeff());
      }
    }
    // Round-off floor for unloaded models: 1e-6 of the force that moves a typical node by
    // a typical element size (k_ii ≈ m_i λmax in the scaled masses; the median mass, as
    // mass-scaled slivers are far heavier).
    std::vector<double> m(mass.data(), mass.data() + mass.size());
    std::nth_element(m.begin(), m.begin() + static_cast<long>(m.size() / 2), m.end());
    scale = std::max(scale, 1e-6 * m[m.size() / 2] * lmax * h);
    return r / scale;
  };
  const auto tLoop = Clock::now();
  double tLoadEnd = 0, tCheck = 0, tCheckLoad = 0;  // tCheckLoad: the re-checks' share of tLoadEnd
  SolveStatus status = SolveStatus::MaxIterations;
  int n = 0, checkpointStep = 0;  // the checkpoint is the state at the start of step checkpointStep
  int steps = 0;                   // all steps taken, replays after back-offs included
  for (; steps < opt.maxIterations; ++n, ++steps) {
    const double sNow = smoothRamp(static_cast<double>(n) / loadSteps);
    const double sNext = smoothRamp(static_cast<double>(n + 1) / loadSteps);
    const ForceCheck chk = model.internalForce(u, f, ws);
    // An instability under an estimated λmax may be an estimate too low: restart from the
    // last checkpoint with λmax doubled (up to the rigorous bound) before reporting it.
    auto startOver = [&] {  // from u = 0 with masses from the rigorous bound there
      u.setZero();
      model.stiffnessBound(u, rho);
      updateMasses();
      invMass = mass.cwiseInverse();
      checkpoint = lastChecked = u;
      checkpointStep = 0;
    };
    auto replay = [&] {  // from the checkpoint, with the iteration's memory cleared
      lmin = lminGuess * lmax;
      hb = heavyBall(lmax, lmin, opt.timeStepScale);
      u = checkpoint;
      n = checkpointStep - 1;  // replay the load ramp from there
      du.setZero();
      fPrev.setZero();
      relaxSteps = 0;
      std::fill(history.begin(), history.end(), 0.0);
      growth = below = window = 0;
      num = den = 0;
      prevMaxDu = 0;
    };
    // An instability under an estimated λmax may be an estimate too low: restart from the
    // last checkpoint with λmax doubled (up to the rigorous bound) before reporting it.
    auto backOff = [&] {
      if (lmax >= 1.0) return false;
      lmax = std::min(1.0, 2 * lmax);
      if (lmax >= 1.0) startOver();  // at the rigorous bound: as without the estimate (raised contact masses kept)
      replay();
      ++backoffs;
      if (opt.verbose) std::fprintf(stderr, "DR step %d: unstable, lambda_max raised to %.3g\n", n, lmax);
      return true;
    };
    if (chk.invertedElement >= 0) {
      if (opt.verbose) {  // which state went bad, for diagnosis
        int bad = -1;
        for (int i = 0; i < N && bad < 0; ++i)
          if (!u.col(i).allFinite()) bad = i;
        std::fprintf(stderr, "DR step %d: element %d J <= 0 or NaN (first non-finite node %d%s)\n", n,
                     chk.invertedElement, bad,
                     bad >= 0 && std::find(opt.contact.nodes.begin(), opt.contact.nodes.end(), bad) != opt.contact.nodes.end()
                         ? ", a contact node" : "");
      }
      // An inversion reached by an oscillating blow-up (large, growing, sign-flipping
      // steps) is a divergence; otherwise the load itself (or a ramp too fast for the
      // model) inverts the element. Under an estimated λmax any inversion may be a fast
      // blow-up: retry first.
      if (backOff()) continue;
      const bool blowUp = growth >= 2 || (growth >= 1 && prevMaxDu > 0.1 * hMin);
      invertedOnRamp = n < loadSteps;
      status = blowUp ? SolveStatus::Diverged : SolveStatus::InvertedElement;
      rep.invertedElement = chk.invertedElement;
      rep.invertedPosition = centroid(model, chk.invertedElement);
      u -= du;  // back to the last (finite, uninverted) state
      if (!u.allFinite()) u = checkpoint;
      break;
    }
    const bool ramping = n < loadSteps;
    // Stable-step re-checks (below) every `interval` steps; during the ramp the deformation
    // grows quickly: five times over it.
    const int interval = ramping ? std::max(10, std::min(opt.recheckInterval, loadSteps / 5)) : opt.recheckInterval;
    // Contact pressure grows with the load, and a sliding 2-cycle barely changes u: the
    // contact masses are checked at every interval, moved or not, here where f = f_int(u).
    // Only on a surface with a continuous normal: a faceted one's curvature is all in its
    // edges, where a node slips rather than cycles (and its 7 queries per node took the
    // default registration's re-checks from 0.04 to 0.17 s).
    if (opt.contact.surface && opt.contact.surface->continuousNormal() && interval > 0 && n > 0 && n % interval == 0) {
      const auto t0 = Clock::now();
      const double margin = std::clamp(1 - 1 / opt.maxEigenSafety, 0.05, 0.2);
      if (raiseContactMasses(opt.contact, model.referencePositions(), u, f, dofs.load, freeMask, sNow, lmax, margin, h,
                             mass, contactMass, threads)) {
        updateMasses();
        invMass = mass.cwiseInverse();
        ++contactMassRaises;
      }
      tCheck += since(t0);
    }
    double maxDu = 0, maxR = 0, dot = 0, rnum = 0, rden = 0;
    const double alpha = hb.alpha, beta = hb.beta;
    double* U = u.data();
    double* D = du.data();
    const double* F = f.data();
    const double* FP = fPrev.data();
    const double* W = freeMask.data();
    const double* V = dofs.value.data();
    const double* Lo = dofs.load.data();
    const double* IM = invMass.data();
    const double* MS = mass.data();
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1) \
    reduction(max : maxDu, maxR) reduction(+ : dot, rnum, rden)
    for (int i = 0; i < ndof; ++i) {
      const double w = W[i], dOld = D[i];
      const double r = w * (sNow * Lo[i] - F[i]);
      const double dFree = beta * dOld + alpha * IM[i / 3] * r;
      const double dNew = w > 0 ? dFree : sNext * V[i] - U[i];
      rnum += w * dOld * (F[i] - FP[i]);
      rden += w * dOld * dOld * MS[i / 3];
      dot += w * dNew * dOld;
      U[i] += dNew;
      D[i] = dNew;
      maxDu = std::max(maxDu, w * std::abs(dNew));
      maxR = std::max(maxR, std::abs(r));
    }
    // Contact nodes that crossed the rigid surface go back onto it (frictionless: the
    // tangential part of their motion is kept).
    // The error bound must see the increments after that correction.
    if (opt.contact.surface && enforceContact(opt.contact, model.referencePositions(), u, du, threads, contactCaches) > 0)
      maxDu = (du.array() * freeMask.array()).abs().maxCoeff();
    std::swap(f, fPrev);
    rep.residual = maxR;
    rep.minJ = chk.minJ;
    if (!std::isfinite(maxDu) || !std::isfinite(maxR)) {
      if (backOff()) continue;
      status = SolveStatus::Diverged;
      u = checkpoint;
      break;
    }
    // Instability: increments growing while flipping sign every step (the highest modes;
    // the load ramp grows them monotonically, a slow oscillation flips them rarely).
    growth = (n > 0 && maxDu > 1.25 * prevMaxDu && dot < 0) ? growth + 1 : 0;
    prevMaxDu = maxDu;
    if (growth >= 4) {
      if (backOff()) continue;
      status = SolveStatus::Diverged;
      u = checkpoint;
      break;
    }
    if (n == loadSteps) tLoadEnd = since(tLoop), tCheckLoad = tCheck;
    // Lowest-frequency estimate (after the ramp: prescribed DOFs then stand still).
    if (!ramping) {
      num += rnum;
      den += rden;
      if (++window >= opt.estimateInterval) {
        if (den > 0 && num > 0 && std::isfinite(num / den)) {
          lmin = std::clamp(num / den, 1e-12, 0.25 * lmax);
          hb = heavyBall(lmax, lmin, opt.timeStepScale);
        }
        num = den = 0;
        window = 0;
      }
      history[relaxSteps % (Wn + 1)] = maxDu;
      ++relaxSteps;
      if (maxDu == 0) {
        err = 0;
      } else if (relaxSteps > Wn) {
        const double old = history[relaxSteps % (Wn + 1)];  // max|Δu| Wn steps ago
        const double rateObs = old > 0 ? std::pow(maxDu / old, 1.0 / Wn) : 1.0;
        // The slowest mode may not show in the increments yet (with skull contact the
        // early quotients overestimate λmin up to 6×): bound its rate as if λmin were the
        // smaller of the estimate and the quarter-wave guess, under the damping in use.
        const double rate = std::max(rateObs, modeRate(hb, std::min(lmin, lminGuess * lmax)));
        err = rate < 1 ? rate / (1 - rate) * maxDu : INFINITY;
      }
      below = opt.safetyFactor * err < opt.tolerance ? below + 1 : 0;
      if (below >= opt.convergedSteps) {
        // f (now in fPrev after the swap) is f_int at the start of this step.
        relResidual = relativeResidual(fPrev, sNow);
        if (relResidual <= opt.residualTolerance) {
          status = SolveStatus::Converged;
          ++n;
          ++steps;
          break;
        }
        below = 0;  // the increments stalled but the forces do not balance: keep going
      }
    }
    // Stable-step re-check at the current deformation (when it has changed by more than a
    // tenth of the smallest element since the last one); checkpoint.
    if (interval > 0 && n > 0 && n % interval == 0 && (u - lastChecked).cwiseAbs().maxCoeff() > 0.1 * hMin) {
      const auto t0 = Clock::now();
      checkpoint = u;
      checkpointStep = n + 1;
      lastChecked = u;
      if (lmax < 1.0) model.stiffnessBound(u, need, boundCache);
      else model.stiffnessBound(u, need);
      bool changed = false;
      for (int e = 0; e < M; ++e)
        if (need[e] > rho[e]) {
          rho[e] = 1.2 * need[e];
          changed = true;
        }
      if (changed) {
        updateMasses();
        invMass = mass.cwiseInverse();
      }
      // The true λmax moves with the deformation even where the bound still holds.
      estimateLambdaMax(opt.recheckEigenIterations);
      tCheck += since(t0);
    } else if (interval > 0 && n > 0 && n % interval == 0) {
      checkpoint = u;
      checkpointStep = n + 1;
    }
    if (opt.progress && n % 50 == 0) {
      double done = 0.3 * std::min(1.0, static_cast<double>(n) / loadSteps);
      if (!ramping && std::isfinite(err) && err > 0) {
        if (!(firstBound > 0)) firstBound = err;
        const double span = std::log(firstBound / (opt.tolerance / opt.safetyFactor));
        done = 0.3 + 0.7 * std::clamp(span > 0 ? std::log(firstBound / err) / span : 1.0, 0.0, 1.0);
      }
      opt.progress(shown = std::max(shown, done));  // the bound may rise again: never show less done
    }
    if (opt.verbose && opt.recheckInterval > 0 && n > 0 && n % opt.recheckInterval == 0)
      std::fprintf(stderr, "DR step %d: max|du| %.3e mm, bound %.3e mm, lambda_min %.3e, residual %.3e uN\n", n, maxDu,
                   err, lmin, maxR);
  }
  const double tTotal = since(tLoop);
  if (tLoadEnd == 0) tLoadEnd = tTotal, tCheckLoad = tCheck;
  // load and relax are the steps' time; the re-checks (in either phase) are counted apart
  rep.timings.push_back({"load", tLoadEnd - tCheckLoad});
  rep.timings.push_back({"relax", std::max(0.0, tTotal - tLoadEnd - (tCheck - tCheckLoad))});
  rep.timings.push_back({"recheck", tCheck});
  rep.status = status;
  rep.iterations = steps;
  rep.errorEstimate = err;
  // Final state: residual and min J at the returned u.
  {
    const ForceCheck chk = model.internalForce(u, f, ws);
    rep.minJ = chk.minJ;
    double maxR = 0;
    for (int i = 0; i < ndof; ++i)
      if (!dofs.constrained.data()[i]) maxR = std::max(maxR, std::abs(dofs.load.data()[i] - f.data()[i]));
    rep.residual = maxR;
  }
  std::ostringstream os;
  os << "dynamic relaxation: " << toString(status) << " after " << steps << " steps (" << loadSteps
     << " loading; lambda_max " << lmax << " of the bound, estimate " << lmaxEstimate << ", " << backoffs
     << " back-offs" << (floored ? ", stiffness-scaled masses" : "")
     << (contactMassRaises > 0 ? ", contact masses raised at " + std::to_string(contactMassRaises) + " re-checks" : "")
     << "), error bound " << err << " mm, residual " << rep.residual << " uN";
  if (std::isfinite(relResidual)) os << " (relative " << relResidual << ")";  // checked only once the bound held
  os << ", min J " << rep.minJ;
  if (rep.invertedElement >= 0)
    os << ", inverted element " << rep.invertedElement << " at (" << rep.invertedPosition.transpose() << ") mm";
  rep.message = os.str();
  if (opt.verbose) std::fprintf(stderr, "%s\n", rep.message.c_str());
  return rep;
}
}  // namespace

SolveReport solveDynamicRelaxation(const FeModel& model, const BoundaryConditions& bc, Eigen::Matrix3Xd& u,
                                   const DynamicRelaxationOptions& opt) {
  bool invertedOnRamp = false;
  double reported = 0;  // the last fraction done reported, so that a second run carries on from it
  DynamicRelaxationOptions first = opt;
  if (opt.progress) first.progress = [&](double f) { opt.progress(reported = f); };
  SolveReport rep = relax(model, bc, u, first, invertedOnRamp);
  if (!invertedOnRamp || opt.loadSteps > 0 || rep.iterations >= opt.maxIterations) return rep;
  // An element inverted on the automatic ramp may be one the ramp moved faster than the
  // model can follow (slivers, whose size overstates their height): once more with a ramp
  // five times slower per step and four times longer in lowest periods.
  DynamicRelaxationOptions slower = opt;
  slower.rampStepFraction /= 5;
  slower.rampPeriods *= 4;
  slower.maxIterations = opt.maxIterations - rep.iterations;  // one step budget for both runs
  if (opt.progress) slower.progress = [&](double f) { opt.progress(reported + (1 - reported) * f); };
  if (opt.verbose) std::fprintf(stderr, "DR: element inverted on the load ramp; again with a slower ramp\n");
  SolveReport again = relax(model, bc, u, slower, invertedOnRamp);
  again.iterations += rep.iterations;
  for (std::size_t i = 0; i < again.timings.size() && i < rep.timings.size(); ++i)
    again.timings[i].seconds += rep.timings[i].seconds;
  again.message += " (second run, slower ramp: the first inverted element " + std::to_string(rep.invertedElement) +
                   " on its ramp after " + std::to_string(rep.iterations) + " steps)";
  return again;
}

}  // namespace brainshift
