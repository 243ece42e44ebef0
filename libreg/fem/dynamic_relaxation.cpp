#include "fem/dynamic_relaxation.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/stopwatch.h"
#include "fem/fe_model_data.h"
#include "fem/fictitious_masses.h"
#include "fem/relaxation_error_bound.h"

namespace brainshift {

namespace {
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

// Norms of one relaxation step, reduced over the DOFs.
struct StepNorms {
  double maxDu = 0;  // max |Δu| over free DOFs, after the contact correction
  double maxR = 0;   // max |r| over free DOFs
  double dot = 0;    // Δu^(n+1) · Δu^n over free DOFs (negative: the step flipped sign)
  double rnum = 0;   // Δu^nᵀ (f^n − f^(n−1)), the lowest-mode quotient's numerator
  double rden = 0;   // Δu^nᵀ M Δu^n, its denominator
};

// The state the relaxation returns to after an instability: u at the start of step `step`.
struct Checkpoint {
  Eigen::Matrix3Xd u;
  int step = 0;
};

// One dynamic-relaxation run (solveDynamicRelaxation). The constructor is the set-up
// (masses, λmax and λmin estimates, load ramp); run() is the step loop.
class Relaxation {
 public:
  Relaxation(const FeModel& model, const DofConstraints& dofs, const DynamicRelaxationOptions& opt, Eigen::Matrix3Xd& u);
  /// invertedOnRamp: the run ended InvertedElement during the load ramp.
  void run(SolveReport& rep, bool& invertedOnRamp);

 private:
  void estimateLambdaMax(int iterations);
  // Instability under an estimated λmax may be an estimate too low: back off to λmax doubled
  // (up to the rigorous bound) and replay from the checkpoint. False at the bound already.
  bool backOff();
  void startOver();
  void replay();
  int recheckInterval(bool ramping) const;
  StepNorms centralDifferenceStep(double sNow, double sNext);
  bool diverging(const StepNorms& s);
  bool converged(const StepNorms& s, double sNow);
  double relativeResidual(const Eigen::Matrix3Xd& fi, double s) const;
  void raiseContactMasses(double sNow);
  void recheckStableStep();
  SolveStatus stopAtInversion(const ForceCheck& chk, SolveReport& rep, bool& invertedOnRamp);
  void reportProgress(bool ramping);
  void finish(SolveReport& rep, SolveStatus status);

  const FeModel& model_;
  const DofConstraints& dofs_;
  const DynamicRelaxationOptions& opt_;
  Eigen::Matrix3Xd& u_;
  const int N_, ndof_, M_, threads_;
  // Re-checks re-evaluate the bound only where F moved by more than the cache's tolerance
  // since: the step follows the power-iteration estimate, well below the bound, and a
  // back-off to the rigorous bound evaluates every element again.
  StiffnessBoundCache boundCache_;
  FictitiousMasses masses_;
  Eigen::VectorXd need_;  // element bounds at a re-check
  double h_ = 0, hMin_ = 0;  // median and smallest element size, mm
  double lmax_ = 1.0;        // λmax(M⁻¹K) ≤ 1 by construction; estimated below
  double lmaxEstimate_ = 1.0, lminGuess_ = 0, lmin_ = 0;
  HeavyBall hb_;
  Eigen::Matrix3Xd freeMask_, balanceMask_;
  Eigen::Matrix3Xd du_, f_, fPrev_;
  Checkpoint checkpoint_;
  Eigen::Matrix3Xd lastChecked_;  // u at the last stable-step re-check
  ForceWorkspace ws_;
  std::vector<SurfaceQueryCache> contactCaches_;
  Eigen::Matrix3Xd eigenVector_;  // power iteration's iterate, kept between estimates
  int eigenSide_ = 0;             // powerIterationLambdaMax's alternation of the difference direction
  int backoffs_ = 0, contactMassRaises_ = 0;
  int loadSteps_ = 0;
  LowestModeEstimate lowest_;
  ErrorBound bound_;
  int growth_ = 0;  // consecutive steps with growing, sign-flipping increments
  double prevMaxDu_ = 0;
  double firstBound_ = 0;  // first finite error bound after the ramp (progress only)
  double shown_ = 0;       // largest fraction done reported so far
  double relResidual_ = NAN;
  int n_ = 0;      // ramp position: steps since the start, replays rewinding it
  int steps_ = 0;  // all steps taken, replays after back-offs included
  double tCheck_ = 0;  // seconds of re-checks
};

Relaxation::Relaxation(const FeModel& model, const DofConstraints& dofs, const DynamicRelaxationOptions& opt,
                       Eigen::Matrix3Xd& u)
    : model_(model),
      dofs_(dofs),
      opt_(opt),
      u_(u),
      N_(model.nodeCount()),
      ndof_(3 * N_),
      M_(model.elementCount()),
      threads_(model.data().threads),
      masses_(model, dofs, opt.stiffnessMasses, boundCache_),
      ws_(model.makeWorkspace()),
      contactCaches_(opt.contact.nodes.size()),
      lowest_(opt.estimateInterval),
      bound_(std::max(1, opt.estimateInterval)) {
  // Initial lowest-frequency guess: quarter wave over the model's extent L with elements of
  // typical size h, λmin/λmax ≈ (π h / 4L)²; refined from the iterates.
  const Eigen::Matrix3Xd& X = model.referencePositions();
  const double L = (X.rowwise().maxCoeff() - X.rowwise().minCoeff()).maxCoeff();
  std::vector<double> sizes(static_cast<std::size_t>(M_));
  for (int e = 0; e < M_; ++e) sizes[e] = std::cbrt(6 * std::sqrt(2.0) * model.elementVolume(e));
  std::nth_element(sizes.begin(), sizes.begin() + M_ / 2, sizes.end());
  h_ = sizes[M_ / 2] * (model.isQuadratic() ? 0.5 : 1.0);
  hMin_ = *std::min_element(sizes.begin(), sizes.end()) * (model.isQuadratic() ? 0.5 : 1.0);
  freeMask_ = (!dofs.constrained).cast<double>();
  du_ = Eigen::Matrix3Xd::Zero(3, N_);
  f_ = Eigen::Matrix3Xd::Zero(3, N_);
  fPrev_ = f_;
  checkpoint_.u = lastChecked_ = u_;
  lminGuess_ = std::clamp(std::pow(M_PI * h_ / (4 * L), 2.0), 1e-10, 0.25);  // relative to λmax
  lmin_ = lminGuess_;
  hb_ = heavyBall(lmax_, lmin_, opt.timeStepScale);
  // λmax estimate at the reference state (f_int(0) = 0), from a deterministic rough start.
  eigenVector_.resize(3, N_);
  for (int i = 0; i < N_; ++i)
    for (int c = 0; c < 3; ++c) eigenVector_(c, i) = ((i * 7 + c * 3) % 11) / 5.0 - 1.0;
  estimateLambdaMax(opt.maxEigenIterations);
  lmin_ = lminGuess_ * lmax_;
  hb_ = heavyBall(lmax_, lmin_, opt.timeStepScale);
  // Ramp: rampPeriods estimated lowest periods, and slow enough that no prescribed node moves
  // more than rampStepFraction of the smallest element per step (the ramp's peak slope is 1.875).
  const double maxPrescribed = dofs.value.cwiseAbs().maxCoeff();
  loadSteps_ =
      opt.loadSteps > 0
          ? opt.loadSteps
          : std::clamp(std::max(static_cast<int>(opt.rampPeriods * 2 * M_PI / std::sqrt(lmin_ / lmax_)),
                                static_cast<int>(std::ceil(1.875 * maxPrescribed / (opt.rampStepFraction * hMin_)))),
                       50, 20000);
  // The convergence check's residual is over free, non-contact DOFs: contact DOFs carry the
  // skull's reaction, which r does not include.
  balanceMask_ = freeMask_;
  for (int node : opt.contact.nodes) balanceMask_.col(node).setZero();
}

void Relaxation::estimateLambdaMax(int iterations) {
  if (opt_.maxEigenIterations <= 0 || backoffs_ > 0) return;  // after a back-off: trust only the bound
  model_.internalForce(u_, f_, ws_);
  const double estimate = powerIterationLambdaMax(model_, u_, f_, freeMask_, masses_.mass(), eigenVector_, ws_,
                                                  iterations, hMin_, eigenSide_);
  if (!(estimate > 0) || !std::isfinite(estimate)) return;  // no usable estimate: keep the current λmax
  lmaxEstimate_ = estimate;
  lmax_ = std::clamp(opt_.maxEigenSafety * lmaxEstimate_, 1e-3, 1.0);
  lmin_ = std::min(lmin_, 0.25 * lmax_);
  hb_ = heavyBall(lmax_, lmin_, opt_.timeStepScale);
}

bool Relaxation::backOff() {
  if (lmax_ >= 1.0) return false;
  lmax_ = std::min(1.0, 2 * lmax_);
  if (lmax_ >= 1.0) startOver();  // at the rigorous bound: as without the estimate (raised contact masses kept)
  replay();
  ++backoffs_;
  if (opt_.verbose) std::fprintf(stderr, "DR step %d: unstable, lambda_max raised to %.3g\n", n_, lmax_);
  return true;
}

// From u = 0 with masses from the rigorous bound there.
void Relaxation::startOver() {
  u_.setZero();
  masses_.resetToBound(u_);
  checkpoint_.u = lastChecked_ = u_;
  checkpoint_.step = 0;
}

// From the checkpoint, with the iteration's memory cleared.
void Relaxation::replay() {
  lmin_ = lminGuess_ * lmax_;
  hb_ = heavyBall(lmax_, lmin_, opt_.timeStepScale);
  u_ = checkpoint_.u;
  n_ = checkpoint_.step - 1;  // the loop's increment takes it to the checkpoint's step
  du_.setZero();
  fPrev_.setZero();
  bound_.reset();
  lowest_.reset();
  growth_ = 0;
  prevMaxDu_ = 0;
}

// Steps between re-checks; during the ramp the deformation grows quickly: five times over it.
int Relaxation::recheckInterval(bool ramping) const {
  return ramping ? std::max(10, std::min(opt_.recheckInterval, loadSteps_ / 5)) : opt_.recheckInterval;
}

// Δu ← β Δu + α M⁻¹ (s_n f_ext − f_int) on free DOFs, the ramp's next value on prescribed
// ones; u ← u + Δu; contact nodes that crossed the rigid surface go back onto it
// (frictionless: the tangential part of their motion is kept), and max|Δu| sees that.
StepNorms Relaxation::centralDifferenceStep(double sNow, double sNext) {
  double maxDu = 0, maxR = 0, dot = 0, rnum = 0, rden = 0;
  const double alpha = hb_.alpha, beta = hb_.beta;
  double* U = u_.data();
  double* D = du_.data();
  const double* F = f_.data();
  const double* FP = fPrev_.data();
  const double* W = freeMask_.data();
  const double* V = dofs_.value.data();
  const double* Lo = dofs_.load.data();
  const double* IM = masses_.inverse().data();
  const double* MS = masses_.mass().data();
  const int ndof = ndof_;
#pragma omp parallel for num_threads(threads_) schedule(static) if (threads_ > 1) \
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
  if (opt_.contact.surface &&
      enforceContact(opt_.contact, model_.referencePositions(), u_, du_, threads_, contactCaches_) > 0)
    maxDu = (du_.array() * freeMask_.array()).abs().maxCoeff();
  return {maxDu, maxR, dot, rnum, rden};
}

// Non-finite, or increments growing while flipping sign (the highest modes; the load ramp
// grows them monotonically, a slow oscillation flips them rarely).
bool Relaxation::diverging(const StepNorms& s) {
  if (!std::isfinite(s.maxDu) || !std::isfinite(s.maxR)) return true;
  growth_ = (n_ > 0 && s.maxDu > 1.25 * prevMaxDu_ && s.dot < 0) ? growth_ + 1 : 0;
  prevMaxDu_ = s.maxDu;
  return growth_ >= 4;
}

// After the ramp (prescribed DOFs then stand still): λmin from the Rayleigh quotients, the
// error bound under the damping in use, and the stop test.
bool Relaxation::converged(const StepNorms& s, double sNow) {
  double quotient = 0;
  if (lowest_.add(s.rnum, s.rden, quotient)) {
    lmin_ = std::clamp(quotient, 1e-12, 0.25 * lmax_);
    hb_ = heavyBall(lmax_, lmin_, opt_.timeStepScale);
  }
  // The slowest mode may not show in the increments yet (with skull contact the early
  // quotients overestimate λmin several times): bound its rate as if λmin were the smaller of
  // the estimate and the quarter-wave guess.
  bound_.update(s.maxDu, modeRate(hb_, std::min(lmin_, lminGuess_ * lmax_)), opt_.safetyFactor, opt_.tolerance);
  if (bound_.stepsBelow() < opt_.convergedSteps) return false;
  // f (now in fPrev after the swap) is f_int at the start of this step.
  relResidual_ = relativeResidual(fPrev_, sNow);
  if (relResidual_ <= opt_.residualTolerance) return true;
  bound_.resetBelow();  // the increments stalled but the forces do not balance: keep going
  return false;
}

// max|r| over free, non-contact DOFs / max(|f_ext|, |reaction|) at load factor s, fi = f_int
// at the start of the step (on a smooth surface contact nodes too: tangentially where pressed).
double Relaxation::relativeResidual(const Eigen::Matrix3Xd& fi, double s) const {
  double r = 0, scale = 0;
  for (int i = 0; i < ndof_; ++i) {
    const double load = s * dofs_.load.data()[i];
    scale = std::max(scale, std::abs(load));
    if (balanceMask_.data()[i] > 0) r = std::max(r, std::abs(load - fi.data()[i]));
    else if (freeMask_.data()[i] == 0) scale = std::max(scale, std::abs(fi.data()[i]));
  }
  // On a surface with a continuous normal the reaction is along it: a touching contact node
  // must balance tangentially (and push, not pull), one off the surface entirely. (At a
  // faceted surface's edges the reaction is not along the pseudo-normal.)
  if (opt_.contact.surface && opt_.contact.surface->continuousNormal()) {
    const Eigen::Matrix3Xd& X0 = model_.referencePositions();
    for (std::size_t k = 0; k < opt_.contact.nodes.size(); ++k) {
      const int i = opt_.contact.nodes[k];
      const Eigen::Vector3d net = (s * dofs_.load.col(i) - fi.col(i)).cwiseProduct(freeMask_.col(i));
      // fi is f_int at the start of the step, before its increment du
      const SurfaceQuery q = contactQuery(opt_.contact, static_cast<int>(k), X0.col(i) + u_.col(i) - du_.col(i));
      const double pn = q.normal.norm() > 0 ? net.dot(q.normal.normalized()) : 0.0;
      const bool pressed = q.signedDistance >= -1e-3 * h_ && pn > 0;
      if (pressed) scale = std::max(scale, pn);
      r = std::max(r, pressed ? (net - pn * q.normal.normalized()).cwiseAbs().maxCoeff() : net.cwiseAbs().maxCoeff());
    }
  }
  // Round-off floor for unloaded models: 1e-6 of the force that moves a typical node by a
  // typical element size (k_ii ≈ m_i λmax in the scaled masses; the median mass, as
  // mass-scaled slivers are far heavier).
  const Eigen::VectorXd& mass = masses_.mass();
  std::vector<double> m(mass.data(), mass.data() + mass.size());
  std::nth_element(m.begin(), m.begin() + static_cast<long>(m.size() / 2), m.end());
  scale = std::max(scale, 1e-6 * m[m.size() / 2] * lmax_ * h_);
  return r / scale;
}

// Contact pressure grows with the load, and a sliding 2-cycle barely changes u: the contact
// masses are checked at every re-check interval, moved or not, where f = f_int(u). Only on a
// surface with a continuous normal: a faceted one's curvature is all in its edges, where a
// node slips rather than cycles (and the 7 queries per node would multiply the re-checks' cost).
void Relaxation::raiseContactMasses(double sNow) {
  if (!opt_.contact.surface || !opt_.contact.surface->continuousNormal()) return;
  const auto t0 = Clock::now();
  const double margin = std::clamp(1 - 1 / opt_.maxEigenSafety, 0.05, 0.2);
  if (masses_.raiseForContact(opt_.contact, u_, f_, dofs_.load, freeMask_, sNow, lmax_, margin, h_, threads_))
    ++contactMassRaises_;
  tCheck_ += secondsSince(t0);
}

// Checkpoint; and when the deformation changed by more than a tenth of the smallest element
// since the last re-check, the element bounds at it (densities raised where an element
// stiffened or shrank: Ogden α = −4.7 in compression) and λmax again (the true λmax moves with
// the deformation even where the bound still holds).
void Relaxation::recheckStableStep() {
  checkpoint_.u = u_;
  checkpoint_.step = n_ + 1;
  if (!((u_ - lastChecked_).cwiseAbs().maxCoeff() > 0.1 * hMin_)) return;
  const auto t0 = Clock::now();
  lastChecked_ = u_;
  if (lmax_ < 1.0) model_.stiffnessBound(u_, need_, boundCache_);
  else model_.stiffnessBound(u_, need_);
  masses_.raiseDensities(need_);
  estimateLambdaMax(opt_.recheckEigenIterations);
  tCheck_ += secondsSince(t0);
}

// An inversion reached by an oscillating blow-up (large, growing, sign-flipping steps) is a
// divergence; otherwise the load itself (or a ramp too fast for the model) inverts the
// element. u goes back to the last finite, uninverted state.
SolveStatus Relaxation::stopAtInversion(const ForceCheck& chk, SolveReport& rep, bool& invertedOnRamp) {
  const bool blowUp = growth_ >= 2 || (growth_ >= 1 && prevMaxDu_ > 0.1 * hMin_);
  invertedOnRamp = n_ < loadSteps_;
  rep.invertedElement = chk.invertedElement;
  rep.invertedPosition = model_.referenceCentroid(chk.invertedElement);
  u_ -= du_;
  if (!u_.allFinite()) u_ = checkpoint_.u;
  return blowUp ? SolveStatus::Diverged : SolveStatus::InvertedElement;
}

// Every 50 steps: the ramp is the first 30 %, then log(bound₀/bound)/log(bound₀/tolerance)
// of the rest; never less than shown before (the bound may rise again).
void Relaxation::reportProgress(bool ramping) {
  if (!opt_.progress || n_ % 50 != 0) return;
  double done = 0.3 * std::min(1.0, static_cast<double>(n_) / loadSteps_);
  const double err = bound_.value();
  if (!ramping && std::isfinite(err) && err > 0) {
    if (!(firstBound_ > 0)) firstBound_ = err;
    const double span = std::log(firstBound_ / (opt_.tolerance / opt_.safetyFactor));
    done = 0.3 + 0.7 * std::clamp(span > 0 ? std::log(firstBound_ / err) / span : 1.0, 0.0, 1.0);
  }
  opt_.progress(shown_ = std::max(shown_, done));
}

void Relaxation::run(SolveReport& rep, bool& invertedOnRamp) {
  const auto tLoop = Clock::now();
  double tLoadEnd = 0, tCheckLoad = 0;  // tCheckLoad: the re-checks' share of tLoadEnd
  SolveStatus status = SolveStatus::MaxIterations;
  for (; steps_ < opt_.maxIterations; ++n_, ++steps_) {
    const double sNow = smoothRamp(static_cast<double>(n_) / loadSteps_);
    const double sNext = smoothRamp(static_cast<double>(n_ + 1) / loadSteps_);
    const ForceCheck chk = model_.internalForce(u_, f_, ws_);
    if (chk.invertedElement >= 0) {
      if (opt_.verbose) {  // which state went bad, for diagnosis
        int bad = -1;
        for (int i = 0; i < N_ && bad < 0; ++i)
          if (!u_.col(i).allFinite()) bad = i;
        const auto& cn = opt_.contact.nodes;
        std::fprintf(stderr, "DR step %d: element %d J <= 0 or NaN (first non-finite node %d%s)\n", n_,
                     chk.invertedElement, bad,
                     bad >= 0 && std::find(cn.begin(), cn.end(), bad) != cn.end() ? ", a contact node" : "");
      }
      if (backOff()) continue;  // under an estimated λmax any inversion may be a fast blow-up
      status = stopAtInversion(chk, rep, invertedOnRamp);
      break;
    }
    const bool ramping = n_ < loadSteps_;
    const int interval = recheckInterval(ramping);
    const bool recheckDue = interval > 0 && n_ > 0 && n_ % interval == 0;
    if (recheckDue) raiseContactMasses(sNow);
    const StepNorms s = centralDifferenceStep(sNow, sNext);
    std::swap(f_, fPrev_);
    rep.residual = s.maxR;
    rep.minJ = chk.minJ;
    if (diverging(s)) {
      if (backOff()) continue;
      status = SolveStatus::Diverged;
      u_ = checkpoint_.u;
      break;
    }
    if (n_ == loadSteps_) tLoadEnd = secondsSince(tLoop), tCheckLoad = tCheck_;
    if (!ramping && converged(s, sNow)) {
      status = SolveStatus::Converged;
      ++n_;
      ++steps_;
      break;
    }
    if (recheckDue) recheckStableStep();
    reportProgress(ramping);
    if (opt_.verbose && opt_.recheckInterval > 0 && n_ > 0 && n_ % opt_.recheckInterval == 0)
      std::fprintf(stderr, "DR step %d: max|du| %.3e mm, bound %.3e mm, lambda_min %.3e, residual %.3e uN\n", n_,
                   s.maxDu, bound_.value(), lmin_, s.maxR);
  }
  const double tTotal = secondsSince(tLoop);
  if (tLoadEnd == 0) tLoadEnd = tTotal, tCheckLoad = tCheck_;
  // load and relax are the steps' time; the re-checks (in either phase) are counted apart
  rep.timings.push_back({"load", tLoadEnd - tCheckLoad});
  rep.timings.push_back({"relax", std::max(0.0, tTotal - tLoadEnd - (tCheck_ - tCheckLoad))});
  rep.timings.push_back({"recheck", tCheck_});
  finish(rep, status);
}

void Relaxation::finish(SolveReport& rep, SolveStatus status) {
  rep.status = status;
  rep.iterations = steps_;
  rep.errorEstimate = bound_.value();
  const ForceCheck chk = model_.internalForce(u_, f_, ws_);  // at the returned u
  rep.minJ = chk.minJ;
  rep.residual = maxFreeResidual(dofs_, 1.0, f_);
  std::ostringstream os;
  os << "dynamic relaxation: " << toString(status) << " after " << steps_ << " steps (" << loadSteps_
     << " loading; lambda_max " << lmax_ << " of the bound, estimate " << lmaxEstimate_ << ", " << backoffs_
     << " back-offs" << (masses_.stiffnessFloored() ? ", stiffness-scaled masses" : "")
     << (contactMassRaises_ > 0 ? ", contact masses raised at " + std::to_string(contactMassRaises_) + " re-checks" : "")
     << "), error bound " << bound_.value() << " mm, residual " << rep.residual << " uN";
  if (std::isfinite(relResidual_)) os << " (relative " << relResidual_ << ")";  // checked only once the bound held
  os << ", min J " << rep.minJ;
  if (rep.invertedElement >= 0)
    os << ", inverted element " << rep.invertedElement << " at (" << rep.invertedPosition.transpose() << ") mm";
  rep.message = os.str();
}

// One run; invertedOnRamp: it ended InvertedElement during the load ramp.
SolveReport relax(const FeModel& model, const BoundaryConditions& bc, Eigen::Matrix3Xd& u,
                  const DynamicRelaxationOptions& opt, bool& invertedOnRamp) {
  invertedOnRamp = false;
  const auto tStart = Clock::now();
  SolveReport rep;
  const DofConstraints dofs = resolveBoundaryConditions(model, bc);
  u.setZero(3, model.nodeCount());
  Relaxation r(model, dofs, opt, u);
  rep.timings.push_back({"setup", secondsSince(tStart)});
  r.run(rep, invertedOnRamp);
  if (opt.verbose) std::fprintf(stderr, "%s\n", rep.message.c_str());
  return rep;
}
}  // namespace

double smoothRamp(double t) {
  if (t <= 0) return 0;
  if (t >= 1) return 1;
  return t * t * t * (10 + t * (-15 + 6 * t));
}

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
