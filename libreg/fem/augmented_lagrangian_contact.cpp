#include "fem/augmented_lagrangian_contact.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <stdexcept>

namespace brainshift {

AugmentedLagrangianContact::AugmentedLagrangianContact(const ContactConstraint& contact, const Eigen::Matrix3Xd& X0,
                                                       double penalty, double tolerance, double h)
    : contact_(contact),
      X0_(X0),
      nc_(contact.surface ? static_cast<int>(contact.nodes.size()) : 0),
      k_(penalty),
      tolerance_(tolerance),
      h_(h),
      lambda_(static_cast<std::size_t>(nc_), 0.0),
      active_(static_cast<std::size_t>(nc_), 0) {
  if (!contact.levels.empty() && contact.levels.size() != contact.nodes.size())
    throw std::invalid_argument("solveNewton: contact.levels must be empty or hold one level per contact node");
}

SurfaceQuery AugmentedLagrangianContact::query(int k, const Eigen::Matrix3Xd& u) const {
  const int i = contact_.nodes[k];
  return contactQuery(contact_, k, X0_.col(i) + u.col(i));
}

void AugmentedLagrangianContact::activateTouching(const Eigen::Matrix3Xd& u) {
  // Left inactive, about a third of the skull's nodes are pushed through by the first
  // solve and join only after it.
  for (int k = 0; k < nc_; ++k) active_[k] = query(k, u).signedDistance >= -tolerance_;
}

void AugmentedLagrangianContact::addForces(const Eigen::Matrix3Xd& u, Eigen::Matrix3Xd& f) const {
  for (int k = 0; k < nc_; ++k) {
    if (!active_[k]) continue;
    const SurfaceQuery q = query(k, u);
    f.col(contact_.nodes[k]) += pressure(k, q) * q.normal;
  }
}

void AugmentedLagrangianContact::addEnergy(const Eigen::Matrix3Xd& u, double& e) const {
  for (int k = 0; k < nc_; ++k) {
    if (!active_[k]) continue;
    const double g = query(k, u).signedDistance;
    e += lambda_[k] * g + 0.5 * k_ * g * g;  // ∫ (λ + k g) dg: the force of addForces is its gradient
  }
}

void AugmentedLagrangianContact::addHessian(const Eigen::Matrix3Xd& u, const std::vector<int>& freeOf,
                                            Eigen::SparseMatrix<double>& K, Eigen::SparseMatrix<double>* P) const {
  // Without the curvature term p ∇²g (e.g. −p/R tangentially on a convex obstacle of radius
  // R) Newton converges only linearly while a loaded node slides over a curved surface.
  const double delta = 1e-2 * h_;  // mm: smooths the jumps of a faceted surface's normal
  for (int k = 0; k < nc_; ++k) {
    if (!active_[k]) continue;
    const int i = contact_.nodes[k];
    const Eigen::Vector3d xi = X0_.col(i) + u.col(i);
    const double level = contact_.levels.empty() ? 0.0 : contact_.levels[static_cast<std::size_t>(k)];
    const SurfaceQuery q = contact_.surface->queryLevel(xi, level);
    const Eigen::Matrix3d kn = k_ * q.normal * q.normal.transpose();
    const Eigen::Matrix3d curvature = pressure(k, q) * contact_.surface->gapHessian(xi, level, delta);
    const Eigen::Matrix3d Kn = kn + curvature;
    // Where the surface bulges into the body (p ∇²g with negative eigenvalues, ~p/s at a
    // rounded kink) the curvature can make K indefinite; P must stay SPD. K keeps it: CG
    // answers K's system.
    Eigen::Matrix3d Pn = Kn;
    if (P) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(curvature);
      Pn = kn + es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() * es.eigenvectors().transpose();
    }
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const int fa = freeOf[3 * i + a], fb = freeOf[3 * i + b];
        if (fa < 0 || fb < 0 || fa < fb) continue;
        K.coeffRef(fa, fb) += Kn(a, b);
        if (P) P->coeffRef(fa, fb) += Pn(a, b);
      }
  }
}

void AugmentedLagrangianContact::followSurface(Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& from) const {
  // With the penalty k the curvature error Δs²/2R of a slide Δs on a radius R would cost
  // k Δs²/2R of force; corrected, Newton keeps its quadratic convergence while nodes slide.
  for (int k = 0; k < nc_; ++k) {
    if (!active_[k]) continue;
    const int i = contact_.nodes[k];
    const SurfaceQuery q0 = query(k, from);
    const SurfaceQuery q = query(k, x);
    const double predicted = q0.signedDistance + q0.normal.dot(x.col(i) - from.col(i));
    // along the distance gradient (x − c)/g where the closest point c is well defined (at an
    // edge or vertex of a faceted surface it differs from the pseudo-normal), so that g
    // changes by exactly the correction
    const Eigen::Vector3d d = X0_.col(i) + x.col(i) - q.closest;
    const Eigen::Vector3d n = d.norm() > 1e-6 * h_ ? Eigen::Vector3d(d / q.signedDistance) : q.normal;
    x.col(i) -= (q.signedDistance - predicted) * n;
  }
}

bool AugmentedLagrangianContact::projectPredictor(Eigen::Matrix3Xd& u, const Eigen::Matrix3Xd& uStart,
                                                  bool& projected, bool& activated) {
  // Newton then starts near the constraint instead of from penalty forces k g far beyond the
  // loads. (Sliding along the surface is not limited.)
  projected = activated = false;
  bool ok = true;
  for (int k = 0; ok && k < nc_; ++k) {
    const int i = contact_.nodes[k];
    const SurfaceQuery q = query(k, u);
    if (q.signedDistance <= tolerance_) continue;
    const SurfaceQuery q0 = query(k, uStart);
    ok = q0.normal.dot(u.col(i) - uStart.col(i)) + q0.signedDistance <= 0.5 * h_;
    u.col(i) = q.closest - X0_.col(i);
    if (!active_[k]) activated = true;
    active_[k] = 1;
    projected = true;
  }
  return ok;
}

AugmentedLagrangianContact::Update AugmentedLagrangianContact::updateMultipliers(const Eigen::Matrix3Xd& u) {
  penetration_ = 0;
  double separation = 0;  // largest gap of an active node: pushed by λ + k g > 0 while off the surface
  Update up;
  std::vector<double> p(static_cast<std::size_t>(nc_), 0.0);
  for (int k = 0; k < nc_; ++k) {
    const SurfaceQuery q = query(k, u);
    penetration_ = std::max(penetration_, q.signedDistance);
    if (active_[k]) {
      separation = std::max(separation, -q.signedDistance);
      p[k] = pressure(k, q);
      if (p[k] < 0) {
        active_[k] = 0;
        p[k] = 0;
        up.changed = true;
      }
    } else if (q.signedDistance > tolerance_) {
      active_[k] = 1;
      p[k] = pressure(k, q);
      up.changed = true;
    }
  }
  activeCount_ = static_cast<int>(std::count(active_.begin(), active_.end(), 1));
  up.accepted = !up.changed && penetration_ <= tolerance_ && separation <= tolerance_;
  if (up.accepted) return up;
  lambda_ = p;
  ++updates_;
  return up;
}

void AugmentedLagrangianContact::restore(const State& s) {
  lambda_ = s.lambda;
  active_ = s.active;
}

}  // namespace brainshift
