#pragma once
// The rigid surface of a job's frictionless contact (the skull, or a scene's surface file):
// the triangles as they are, or smoothed into a C² surface for Newton, with the contact
// nodes' rest levels. `brainshift solve` and `brainshift register` both build it here.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "core/rigid_surface.h"
#include "fem/contact.h"
#include "mesh/surface_io.h"

namespace brainshift {

/// How the contact surface is built from its triangles.
struct ContactSurfaceOptions {
  /// false: the triangles themselves (closest-point projection on the facets); true: the
  /// tricubic B-spline of their signed distance (SmoothedSurface), whose normal turns
  /// continuously across the facets' edges.
  bool smoothed = false;
  double spacingMm = 1.0;  ///< smoothed: B-spline grid spacing, mm (edges rounded over ~2 spacings)
  int threads = 0;         ///< smoothed: threads sampling the grid (0: OpenMP's default)

  /// Smoothed: the box the B-spline grid covers (plus its band of five spacings).
  enum class GridBox {
    Surface,      ///< the triangles' own bounding box
    AroundNodes,  ///< the nodes' bounding box (X) grown by a fifth of its largest extent on every
                  ///< side, clipped to the triangles' box: where the nodes can go; InputError
                  ///< "<name> does not overlap the mesh" when the two boxes do not overlap
  };
  GridBox gridBox = GridBox::Surface;

  /// Smoothed: the levels of the smoothed surface the contact nodes keep (ContactConstraint::levels).
  enum class RestLevels {
    AllNodes,       ///< every contact node its own rest level (setRestLevels(contact, X)): all start on
                    ///< their own level set, as the nodes of a mesh's own outline do
    NodesOnFacets,  ///< the nodes on the triangles at rest their own level, every other node level 0,
                    ///< the smoothed surface itself (setRestLevels(contact, X, faceted))
  };
  RestLevels restLevels = RestLevels::AllNodes;

  std::string name = "contact surface";  ///< the surface in error messages (e.g. its file)
};

/// Builds the rigid surface of `triangles` (closed, outward oriented; LPS mm) and points
/// `contact.surface` at it; with options.smoothed, also sets `contact.levels` for the
/// contact nodes `contact.nodes`, whose rest positions are the columns of `X` (mm, 3×N,
/// indexed by node id). The returned surface owns what contact.surface points to and must
/// outlive its use. Throws InputError for a surface that is not closed and manifold
/// (makeRigidSurface), an empty grid box, or a grid too large for the spacing.
std::unique_ptr<RigidSurface> makeContactSurface(const TriangleSurface& triangles, const Eigen::Matrix3Xd& X,
                                                 const ContactSurfaceOptions& options, ContactConstraint& contact);

}  // namespace brainshift
