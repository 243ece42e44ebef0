#include "fem/contact.h"

namespace brainshift {

int enforceContact(const ContactConstraint& contact, const Eigen::Matrix3Xd& X, Eigen::Matrix3Xd& u,
                   Eigen::Matrix3Xd& du, int threads) {
  if (!contact.surface) return 0;
  int corrected = 0;
  const int n = static_cast<int>(contact.nodes.size());
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1) reduction(+ : corrected)
  for (int k = 0; k < n; ++k) {
    const int i = contact.nodes[k];
    const SurfaceQuery q = contact.surface->query(X.col(i) + u.col(i));
    if (q.signedDistance <= 0) continue;
    // The increment actually taken this step ends on the surface...
    du.col(i) += q.closest - (X.col(i) + u.col(i));
    u.col(i) = q.closest - X.col(i);
    // ...and carries no outward momentum into the next one.
    const double outward = du.col(i).dot(q.normal);
    if (outward > 0) du.col(i) -= outward * q.normal;
    ++corrected;
  }
  return corrected;
}

}  // namespace brainshift
