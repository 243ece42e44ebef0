#include "fem/contact.h"

#include <cmath>
#include <stdexcept>

namespace brainshift {

namespace {
// Projects node i back onto the surface (its level) if q says it is outside; true when corrected.
bool project(const SurfaceQuery& q, const Eigen::Vector3d& Xi, Eigen::Matrix3Xd& u, Eigen::Matrix3Xd& du, int i) {
  if (q.signedDistance <= 0) return false;
  // The increment actually taken this step ends on the surface...
  du.col(i) += q.closest - (Xi + u.col(i));
  u.col(i) = q.closest - Xi;
  // ...and carries no outward momentum into the next one.
  const Eigen::Vector3d n = q.normal.normalized();  // a smoothed surface's normal is a gradient, |n| ≈ 1
  const double outward = du.col(i).dot(n);
  if (outward > 0) du.col(i) -= outward * n;
  return true;
}
}  // namespace

void setRestLevels(ContactConstraint& contact, const Eigen::Matrix3Xd& X) {
  contact.levels.assign(contact.nodes.size(), 0.0);
  if (!contact.surface) return;
  for (std::size_t k = 0; k < contact.nodes.size(); ++k)
    contact.levels[k] = contact.surface->query(X.col(contact.nodes[k])).signedDistance;
}

void setRestLevels(ContactConstraint& contact, const Eigen::Matrix3Xd& X, const RigidSurface& exact) {
  setRestLevels(contact, X);
  for (std::size_t k = 0; k < contact.nodes.size(); ++k)
    if (!(std::abs(exact.query(X.col(contact.nodes[k])).signedDistance) <= 1e-6)) contact.levels[k] = 0.0;
}

namespace {
// Projects every contact node that query(k, x, q) finds (true) outside its level; the count.
template <typename Query>
int projectOutsideNodes(const ContactConstraint& contact, const Eigen::Matrix3Xd& X, Eigen::Matrix3Xd& u,
                        Eigen::Matrix3Xd& du, int threads, Query&& query) {
  if (!contact.levels.empty() && contact.levels.size() != contact.nodes.size())
    throw std::invalid_argument("enforceContact: contact.levels must be empty or hold one level per contact node");
  int corrected = 0;
  const int n = static_cast<int>(contact.nodes.size());
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1) reduction(+ : corrected)
  for (int k = 0; k < n; ++k) {
    const int i = contact.nodes[k];
    const Eigen::Vector3d x = X.col(i) + u.col(i);
    // A non-finite state is the solver's to report; the surface must not see it.
    SurfaceQuery q;
    if (!x.allFinite() || !query(k, x, q)) continue;
    corrected += project(q, X.col(i), u, du, i);
  }
  return corrected;
}
}  // namespace

int enforceContact(const ContactConstraint& contact, const Eigen::Matrix3Xd& X, Eigen::Matrix3Xd& u,
                   Eigen::Matrix3Xd& du, int threads) {
  if (!contact.surface) return 0;
  return projectOutsideNodes(contact, X, u, du, threads, [&](int k, const Eigen::Vector3d& x, SurfaceQuery& q) {
    q = contactQuery(contact, k, x);
    return true;
  });
}

int enforceContact(const ContactConstraint& contact, const Eigen::Matrix3Xd& X, Eigen::Matrix3Xd& u,
                   Eigen::Matrix3Xd& du, int threads, std::vector<SurfaceQueryCache>& caches) {
  if (!contact.surface) return 0;
  if (caches.size() != contact.nodes.size()) throw std::logic_error("enforceContact: one cache per contact node");
  return projectOutsideNodes(contact, X, u, du, threads, [&](int k, const Eigen::Vector3d& x, SurfaceQuery& q) {
    if (caches[k].provablyInside(x)) return false;
    const double level = contact.levels.empty() ? 0.0 : contact.levels[static_cast<std::size_t>(k)];
    q = contact.surface->queryLevelCached(x, level, caches[k]);
    return true;
  });
}

}  // namespace brainshift
