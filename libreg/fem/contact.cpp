#include "fem/contact.h"

#include <stdexcept>

namespace brainshift {

namespace {
// Projects node i back onto the surface if q says it is outside; true when corrected.
bool project(const SurfaceQuery& q, const Eigen::Vector3d& Xi, Eigen::Matrix3Xd& u, Eigen::Matrix3Xd& du, int i) {
  if (q.signedDistance <= 0) return false;
  // The increment actually taken this step ends on the surface...
  du.col(i) += q.closest - (Xi + u.col(i));
  u.col(i) = q.closest - Xi;
  // ...and carries no outward momentum into the next one.
  const double outward = du.col(i).dot(q.normal);
  if (outward > 0) du.col(i) -= outward * q.normal;
  return true;
}
}  // namespace

int enforceContact(const ContactConstraint& contact, const Eigen::Matrix3Xd& X, Eigen::Matrix3Xd& u,
                   Eigen::Matrix3Xd& du, int threads) {
  if (!contact.surface) return 0;
  int corrected = 0;
  const int n = static_cast<int>(contact.nodes.size());
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1) reduction(+ : corrected)
  for (int k = 0; k < n; ++k) {
    const int i = contact.nodes[k];
    if (!u.col(i).allFinite()) continue;
    corrected += project(contact.surface->query(X.col(i) + u.col(i)), X.col(i), u, du, i);
  }
  return corrected;
}

int enforceContact(const ContactConstraint& contact, const Eigen::Matrix3Xd& X, Eigen::Matrix3Xd& u,
                   Eigen::Matrix3Xd& du, int threads, std::vector<SurfaceQueryCache>& caches) {
  if (!contact.surface) return 0;
  if (caches.size() != contact.nodes.size()) throw std::logic_error("enforceContact: one cache per contact node");
  int corrected = 0;
  const int n = static_cast<int>(contact.nodes.size());
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1) reduction(+ : corrected)
  for (int k = 0; k < n; ++k) {
    const int i = contact.nodes[k];
    const Eigen::Vector3d x = X.col(i) + u.col(i);
    // A non-finite state is the solver's to report; the surface must not see it.
    if (!x.allFinite() || caches[k].provablyInside(x)) continue;
    corrected += project(contact.surface->queryCached(x, caches[k]), X.col(i), u, du, i);
  }
  return corrected;
}

}  // namespace brainshift
