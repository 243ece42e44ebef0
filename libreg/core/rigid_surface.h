#pragma once
// A rigid closed surface (e.g. the inner skull) that contact keeps nodes inside of.
// The FE layer sees only this interface; the mesh layer implements it (CGAL AABB tree).
#include <Eigen/Core>
#include <limits>
#include <vector>

namespace brainshift {

/// Closest-point query on a closed, outward-oriented triangle surface.
struct SurfaceQuery {
  Eigen::Vector3d closest;    ///< closest surface point, mm (LPS)
  Eigen::Vector3d normal;     ///< outward unit normal there (angle-weighted pseudo-normal at edges/vertices)
  double signedDistance = 0;  ///< |x − closest|, positive outside the surface (penetration), negative inside
};

/// Per-point state for repeated queries of a slowly moving point (one per contact node).
/// With d = |signed distance| at `centre`, every triangle within d + 2·reach of `centre` is in
/// `triangles`; the closest point of any x with |x − centre| ≤ reach lies on one of them
/// (d(x) ≤ d + reach, so |c(x) − centre| ≤ d(x) + reach), so answers from the list are exact.
struct SurfaceQueryCache {
  Eigen::Vector3d centre = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double reach = -1;                ///< mm; < 0: empty (refresh at the next query)
  double centreDistance = 0;        ///< signed distance at `centre`, mm
  std::vector<int> triangles;       ///< ids of the candidate triangles (implementation-defined)

  /// True when x is certainly strictly inside: within the clearance ball of an inside centre.
  bool provablyInside(const Eigen::Vector3d& x) const {
    return reach >= 0 && centreDistance < 0 && (x - centre).squaredNorm() < centreDistance * centreDistance;
  }
};

class RigidSurface {
 public:
  virtual ~RigidSurface() = default;
  /// Thread-safe query.
  virtual SurfaceQuery query(const Eigen::Vector3d& x) const = 0;
  /// The same answer as query(x), computed from `cache` while x stays within its reach and
  /// refreshing it otherwise. Thread-safe for distinct caches. Default: no caching.
  virtual SurfaceQuery queryCached(const Eigen::Vector3d& x, SurfaceQueryCache& cache) const {
    (void)cache;
    return query(x);
  }
};

}  // namespace brainshift
