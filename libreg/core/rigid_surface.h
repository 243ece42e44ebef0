#pragma once
// A rigid closed surface (e.g. the inner skull) that contact keeps nodes inside of.
// The FE layer sees only this interface; the mesh layer implements it (CGAL AABB tree).
#include <Eigen/Core>

namespace brainshift {

/// Closest-point query on a closed, outward-oriented triangle surface.
struct SurfaceQuery {
  Eigen::Vector3d closest;    ///< closest surface point, mm (LPS)
  Eigen::Vector3d normal;     ///< outward unit normal there (angle-weighted pseudo-normal at edges/vertices)
  double signedDistance = 0;  ///< |x − closest|, positive outside the surface (penetration), negative inside
};

class RigidSurface {
 public:
  virtual ~RigidSurface() = default;
  /// Thread-safe query.
  virtual SurfaceQuery query(const Eigen::Vector3d& x) const = 0;
};

}  // namespace brainshift
