#pragma once
// Closest points on an open triangle surface (e.g. the exposed cortex seen intraoperatively),
// with a flag for points whose closest point lies on the surface's boundary (its rim).
#include <Eigen/Core>
#include <vector>

#include "mesh/surface_io.h"

namespace brainshift {

/// Closest point of one query on the surface.
struct SurfaceProjection {
  Eigen::Vector3d closest = Eigen::Vector3d::Zero();  ///< closest surface point, LPS mm
  double distance = 0;                                ///< |x − closest|, mm
  bool onBoundary = false;  ///< closest point on a boundary edge (or vertex) of the surface: x lies beyond its rim
};

/// Projects every column of `points` (3×n, LPS mm) onto `surface` (CGAL AABB tree).
/// A boundary edge is an edge used by one triangle only. Throws InputError on an empty surface.
std::vector<SurfaceProjection> projectOntoSurface(const Eigen::Matrix3Xd& points, const TriangleSurface& surface);

/// Projects every point along the line through it with direction `direction`: the nearest
/// intersection of that line with the surface (either side). Points whose line misses the
/// surface get onBoundary = true (they lie outside its footprint) and closest = the point.
std::vector<SurfaceProjection> projectAlongDirection(const Eigen::Matrix3Xd& points, const TriangleSurface& surface,
                                                     const Eigen::Vector3d& direction);

/// Area-weighted mean unit normal of the surface (orientation of its triangles).
Eigen::Vector3d meanNormal(const TriangleSurface& surface);

/// |Σ a_f n_f| / Σ a_f over the triangles (unit normals n_f, areas a_f): 1 for a surface whose
/// triangles all face one way, near 0 when their orientations cancel (a surface together with
/// its reversed copy), which leaves meanNormal without a meaningful direction. 0 for no area.
double normalCoherence(const TriangleSurface& surface);

}  // namespace brainshift
