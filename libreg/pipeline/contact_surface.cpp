#include "pipeline/contact_surface.h"

#include "core/error.h"
#include "fem/smoothed_surface.h"
#include "mesh/rigid_surface_aabb.h"

namespace brainshift {

std::unique_ptr<RigidSurface> makeContactSurface(const TriangleSurface& triangles, const Eigen::Matrix3Xd& X,
                                                 const ContactSurfaceOptions& o, ContactConstraint& contact) {
  std::unique_ptr<RigidSurface> faceted = makeRigidSurface(triangles);
  if (!o.smoothed) {
    contact.surface = faceted.get();
    return faceted;
  }
  Eigen::Vector3d lo = triangles.V.rowwise().minCoeff(), hi = triangles.V.rowwise().maxCoeff();
  if (o.gridBox == ContactSurfaceOptions::GridBox::AroundNodes) {
    // The grid covers where the nodes can go — their box grown by a fifth of its extent on
    // every side — within the surface's box (beyond it φ is outside anyway).
    const Eigen::Vector3d nodesLo = X.rowwise().minCoeff(), nodesHi = X.rowwise().maxCoeff();
    const double grow = 0.2 * (nodesHi - nodesLo).maxCoeff();
    lo = (nodesLo.array() - grow).max(lo.array());
    hi = (nodesHi.array() + grow).min(hi.array());
    if (!(hi.array() > lo.array()).all()) throw InputError(o.name + " does not overlap the mesh");
  }
  SmoothedSurfaceOptions so;
  so.spacing = o.spacingMm;
  so.threads = o.threads;
  auto smoothed = std::make_unique<SmoothedSurface>(*faceted, lo, hi, so);
  contact.surface = smoothed.get();
  // A smoothed surface passes near the faceted one's vertices, not through them.
  if (o.restLevels == ContactSurfaceOptions::RestLevels::AllNodes) setRestLevels(contact, X);
  else setRestLevels(contact, X, *faceted);
  return smoothed;
}

}  // namespace brainshift
