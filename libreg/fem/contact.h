#pragma once
// Frictionless contact of chosen nodes with a rigid closed surface (the skull), enforced
// kinematically in explicit iterations (dynamic relaxation): a node that crossed the
// surface is put back onto it and loses the outward normal part of its increment, so it
// may slide along the surface but not leave its inside.
#include <Eigen/Core>
#include <vector>

#include "core/rigid_surface.h"

namespace brainshift {

/// Nodes kept inside a rigid surface.
struct ContactConstraint {
  const RigidSurface* surface = nullptr;  ///< closed, outward-oriented; not owned
  std::vector<int> nodes;                 ///< node ids (free DOFs only)
  /// Per node (as `nodes`): the level of the surface's signed distance it must stay at or
  /// below (RigidSurface::queryLevel). Empty: 0 for all, the surface itself.
  std::vector<double> levels;
};

/// Contact node k's (an index into contact.nodes) query at position x, against its level.
inline SurfaceQuery contactQuery(const ContactConstraint& contact, int k, const Eigen::Vector3d& x) {
  return contact.surface->queryLevel(x, contact.levels.empty() ? 0.0 : contact.levels[static_cast<std::size_t>(k)]);
}

/// Sets every contact node's level to the surface's signed distance at its rest position X:
/// each node then starts exactly on its own level set (for a smoothed surface, which passes
/// near the nodes of the faceted outline it rounds, not through them).
void setRestLevels(ContactConstraint& contact, const Eigen::Matrix3Xd& X);

/// The same for the nodes that lie on `exact` at rest (|signed distance| ≤ 1e-6 mm: the
/// faceted surface contact.surface stands in for); every other node gets level 0, the
/// surface itself (it may move out to it, or is pushed in if it starts outside).
void setRestLevels(ContactConstraint& contact, const Eigen::Matrix3Xd& X, const RigidSurface& exact);

/// For each contact node with x = X + u outside the surface (signed distance above its level):
///   Δu ← Δu + (c − x),  u ← c − X  (c the closest surface point: Δu is the step actually taken),
///   Δu ← Δu − max(0, Δu·n) n      (no outward momentum into the next step; n the unit normal).
/// Returns the number of nodes corrected. Parallel over nodes; allocation-free.
int enforceContact(const ContactConstraint& contact, const Eigen::Matrix3Xd& X, Eigen::Matrix3Xd& u,
                   Eigen::Matrix3Xd& du, int threads);

/// The same, with one query cache per contact node (caches.size() == contact.nodes.size(),
/// kept between calls): nodes provably inside skip the query, the others search only the
/// triangles near them (RigidSurface::queryCached; with levels, queryLevelCached: a smoothed
/// surface uses the cache for its clearance test only). Identical results, far fewer queries.
int enforceContact(const ContactConstraint& contact, const Eigen::Matrix3Xd& X, Eigen::Matrix3Xd& u,
                   Eigen::Matrix3Xd& du, int threads, std::vector<SurfaceQueryCache>& caches);

}  // namespace brainshift
