#include "fem/smoothed_surface.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/thread_count.h"

namespace brainshift {

namespace {
// Uniform cubic B-spline pieces at t ∈ [0, 1] and their first and second derivatives.
struct Basis {
  double b[4], d1[4], d2[4];
  explicit Basis(double t) {
    const double u = 1 - t, t2 = t * t, t3 = t2 * t;
    b[0] = u * u * u / 6;
    b[1] = (3 * t3 - 6 * t2 + 4) / 6;
    b[2] = (-3 * t3 + 3 * t2 + 3 * t + 1) / 6;
    b[3] = t3 / 6;
    d1[0] = -u * u / 2;
    d1[1] = (3 * t2 - 4 * t) / 2;
    d1[2] = (-3 * t2 + 2 * t + 1) / 2;
    d1[3] = t2 / 2;
    d2[0] = u;
    d2[1] = 3 * t - 2;
    d2[2] = 1 - 3 * t;
    d2[3] = t;
  }
};
}  // namespace

SmoothedSurface::SmoothedSurface(const RigidSurface& exact, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                 const SmoothedSurfaceOptions& o)
    : s_(o.spacing) {
  if (!(o.spacing > 0)) throw InputError("smoothed contact surface: spacing must be > 0 mm (got " + std::to_string(o.spacing) + ")");
  const double band = o.band > 0 ? o.band : 5 * o.spacing;
  if (band < 4 * o.spacing)
    throw InputError("smoothed contact surface: band " + std::to_string(band) + " mm is below 4 spacings");
  if (!lo.allFinite() || !hi.allFinite() || !(hi.array() > lo.array()).all())
    throw InputError("smoothed contact surface: empty or non-finite bounding box");
  // One extra node beyond the band on each side: the spline needs its 4×4×4 neighbours.
  const double margin = band + 2 * s_;
  origin_ = lo.array() - margin;
  const double nodes = (hi - lo + Eigen::Vector3d::Constant(2 * margin)).prod() / (s_ * s_ * s_);
  if (!(nodes < 2.5e8))  // 2 GB of samples
    throw InputError("smoothed contact surface: spacing " + std::to_string(s_) + " mm gives a grid of " +
                     std::to_string(nodes) + " nodes (at most 2.5e8): use a larger spacing");
  for (int a = 0; a < 3; ++a) n_[a] = static_cast<int>(std::ceil((hi[a] - lo[a] + 2 * margin) / s_)) + 1;
  const long total = static_cast<long>(n_[0]) * n_[1] * n_[2];
  d_.assign(static_cast<std::size_t>(total), 0.0);
  // Coarse pass on every C-th node: d is 1-Lipschitz, so a node whose nearest coarse sample
  // is further than band + (its distance to that sample) from the surface is clamped without
  // a query; only the shell around the surface is sampled exactly.
  constexpr int C = 2;
  auto coarseIndex = [&](int i, int a) { return std::min((i + C / 2) / C, (n_[a] - 1) / C); };
  const Eigen::Array3i nc = (n_ - 1) / C + 1;
  std::vector<double> coarse(static_cast<std::size_t>(nc[0]) * nc[1] * nc[2]);
  auto node = [&](int i, int j, int k) -> Eigen::Vector3d { return origin_ + s_ * Eigen::Vector3d(i, j, k); };
  const int threads = o.threads > 0 ? usableThreadCount(o.threads, "SmoothedSurfaceOptions::threads") : omp_get_max_threads();
  const long ncTotal = static_cast<long>(coarse.size());
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
  for (long m = 0; m < ncTotal; ++m) {
    const int i = static_cast<int>(m % nc[0]), j = static_cast<int>((m / nc[0]) % nc[1]), k = static_cast<int>(m / (static_cast<long>(nc[0]) * nc[1]));
    coarse[m] = exact.query(node(std::min(C * i, n_[0] - 1), std::min(C * j, n_[1] - 1), std::min(C * k, n_[2] - 1))).signedDistance;
  }
#pragma omp parallel for schedule(dynamic, 256) num_threads(threads)
  for (long m = 0; m < total; ++m) {
    const int i = static_cast<int>(m % n_[0]), j = static_cast<int>((m / n_[0]) % n_[1]), k = static_cast<int>(m / (static_cast<long>(n_[0]) * n_[1]));
    const int ci = coarseIndex(i, 0), cj = coarseIndex(j, 1), ck = coarseIndex(k, 2);
    const double dc = coarse[ci + static_cast<long>(nc[0]) * (cj + static_cast<long>(nc[1]) * ck)];
    const Eigen::Vector3d x = node(i, j, k);
    const double reach = (x - node(std::min(C * ci, n_[0] - 1), std::min(C * cj, n_[1] - 1), std::min(C * ck, n_[2] - 1))).norm();
    double d;
    if (std::abs(dc) - reach >= band) {
      d = dc > 0 ? band : -band;
    } else {
      d = std::clamp(exact.query(x).signedDistance, -band, band);
    }
    d_[static_cast<std::size_t>(m)] = d;
  }
  // Each component of ∇φ is a convex combination of forward differences (≤ 1 in size): |∇φ| ≤ √3.
  lipschitz_ = std::sqrt(3.0);
}

double SmoothedSurface::evaluate(const Eigen::Vector3d& x, Eigen::Vector3d& gradient, Eigen::Matrix3d* hessian) const {
  if (!x.allFinite()) {  // a diverged trial state: NaN out, never an index from it
    const double nan = std::numeric_limits<double>::quiet_NaN();
    gradient.setConstant(nan);
    if (hessian) hessian->setConstant(nan);
    return nan;
  }
  // Cell (i, j, k) with 1 ≤ i ≤ n − 3 so that nodes i−1 … i+2 exist; beyond the grid, φ grows
  // by the distance to it (no point of a contact scene gets there: the grid holds the band;
  // there the derivatives are only approximate: the clamped axes keep the spline's).
  Eigen::Vector3d u = (x - origin_) / s_;
  Eigen::Vector3d uc;
  int idx[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    uc[a] = std::clamp(u[a], 1.0, n_[a] - 2.0);
    idx[a] = std::min(static_cast<int>(std::floor(uc[a])), n_[a] - 3);
    t[a] = uc[a] - idx[a];
  }
  const Basis bx(t[0]), by(t[1]), bz(t[2]);
  const long sy = n_[0], sz = static_cast<long>(n_[0]) * n_[1];
  double v = 0, gx = 0, gy = 0, gz = 0, hxx = 0, hyy = 0, hzz = 0, hxy = 0, hxz = 0, hyz = 0;
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b) {
      const double* row = &d_[static_cast<std::size_t>((idx[0] - 1) + sy * (idx[1] - 1 + b) + sz * (idx[2] - 1 + c))];
      double r0 = 0, r1 = 0, r2 = 0;  // Σ_a d B_a, Σ_a d B_a', Σ_a d B_a''
      for (int a = 0; a < 4; ++a) {
        r0 += row[a] * bx.b[a];
        r1 += row[a] * bx.d1[a];
        r2 += row[a] * bx.d2[a];
      }
      const double yz = by.b[b] * bz.b[c], dyz = by.d1[b] * bz.b[c], ydz = by.b[b] * bz.d1[c];
      v += r0 * yz;
      gx += r1 * yz;
      gy += r0 * dyz;
      gz += r0 * ydz;
      if (hessian) {
        hxx += r2 * yz;
        hyy += r0 * by.d2[b] * bz.b[c];
        hzz += r0 * by.b[b] * bz.d2[c];
        hxy += r1 * dyz;
        hxz += r1 * ydz;
        hyz += r0 * by.d1[b] * bz.d1[c];
      }
    }
  gradient << gx / s_, gy / s_, gz / s_;
  if (hessian) {
    const double s2 = s_ * s_;
    *hessian << hxx, hxy, hxz, hxy, hyy, hyz, hxz, hyz, hzz;
    *hessian /= s2;
  }
  const Eigen::Vector3d out = s_ * (u - uc);  // mm beyond the grid's valid part
  const double beyond = out.norm();
  if (beyond > 0) {
    v += beyond;
    gradient += out / beyond;
  }
  return v;
}

SurfaceQuery SmoothedSurface::queryLevel(const Eigen::Vector3d& x, double level) const {
  SurfaceQuery q;
  q.signedDistance = evaluate(x, q.normal) - level;
  // The closest point y of the level set: x − y normal to it at y. (A point reached along
  // the gradient from x is off that foot by ~ its distance × the normal's turning, and dynamic
  // relaxation's projections onto it would leave a tangential force at every pressed node.)
  // Alternately onto the level set by Newton steps along ∇φ, then along its tangent plane
  // toward x, until the tangential part of x − y vanishes.
  Eigen::Vector3d y = x, g = q.normal;
  double r = q.signedDistance;
  // Newton steps onto the level set, each at most a spacing long (where |∇φ| is small a full
  // step could jump to another sheet of it); false where φ is flat (the clamped far field).
  auto ontoLevel = [&] {
    for (int it = 0; it < 16 && std::abs(r) > 1e-12 * s_; ++it) {
      const double g2 = g.squaredNorm();
      if (!(g2 > 1e-12)) return false;
      Eigen::Vector3d step = (r / g2) * g;
      if (step.norm() > s_) step *= s_ / step.norm();
      y -= step;
      r = evaluate(y, g) - level;
    }
    return std::abs(r) <= 1e-9 * s_;
  };
  bool onLevel = ontoLevel();
  for (int outer = 0; onLevel && outer < 20; ++outer) {
    const Eigen::Vector3d n = g.normalized(), d = x - y;
    const Eigen::Vector3d t = d - d.dot(n) * n;
    if (!(t.norm() > 1e-10 * s_)) break;
    y += t;
    r = evaluate(y, g) - level;
    onLevel = ontoLevel();
  }
  // No level-set point found (flat φ or no convergence): the first-order estimate.
  if (!onLevel && x.allFinite()) {
    const double g2 = q.normal.squaredNorm();
    y = g2 > 1e-12 ? Eigen::Vector3d(x - (q.signedDistance / g2) * q.normal) : x;
  }
  q.closest = y;
  return q;
}

SurfaceQuery SmoothedSurface::query(const Eigen::Vector3d& x) const { return queryLevel(x, 0.0); }

Eigen::Matrix3d SmoothedSurface::gapHessian(const Eigen::Vector3d& x, double level, double delta) const {
  (void)level;
  (void)delta;
  Eigen::Vector3d g;
  Eigen::Matrix3d H;
  evaluate(x, g, &H);
  return H;
}

SurfaceQuery SmoothedSurface::queryLevelCached(const Eigen::Vector3d& x, double level, SurfaceQueryCache& cache) const {
  const SurfaceQuery q = queryLevel(x, level);
  // φ(y) − level ≤ q.signedDistance + L |y − x| < 0 within |q.signedDistance| / L of x.
  cache.centre = x;
  cache.centreDistance = q.signedDistance / lipschitz_;
  cache.reach = q.signedDistance < 0 ? 0.0 : -1.0;
  return q;
}

}  // namespace brainshift
