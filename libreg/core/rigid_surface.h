#pragma once
// A rigid closed surface (e.g. the inner skull) that contact keeps nodes inside of.
// The FE layer sees only this interface; the mesh layer implements it (CGAL AABB tree).
#include <Eigen/Core>
#include <Eigen/Dense>
#include <limits>
#include <vector>

namespace brainshift {

/// Closest-point query on a closed, outward-oriented triangle surface.
struct SurfaceQuery {
  Eigen::Vector3d closest;    ///< closest surface point, mm (LPS)
  /// outward unit normal there (angle-weighted pseudo-normal at edges/vertices); for a
  /// smoothed surface the gradient of signedDistance (|normal| ≈ 1)
  Eigen::Vector3d normal;
  double signedDistance = 0;  ///< |x − closest| (a smoothed surface: φ(x) − level), positive outside the surface (penetration), negative inside
};

/// Per-point state for repeated queries of a slowly moving point (one per contact node).
/// With d = |signed distance| at `centre`, every triangle within d + 2·reach of `centre` is in
/// `triangles`; the closest point of any x with |x − centre| ≤ reach lies on one of them
/// (d(x) ≤ d + reach, so |c(x) − centre| ≤ d(x) + reach), so answers from the list are exact.
struct SurfaceQueryCache {
  Eigen::Vector3d centre = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double reach = -1;                ///< mm; < 0: empty (refresh at the next query)
  double centreDistance = 0;        ///< signed distance at `centre` (a lower bound of its size: points within it are on its side), mm
  std::vector<int> triangles;       ///< ids of the candidate triangles (implementation-defined)

  /// True when x is certainly strictly inside: within the clearance ball of an inside centre.
  bool provablyInside(const Eigen::Vector3d& x) const {
    return reach >= 0 && centreDistance < 0 && (x - centre).squaredNorm() < centreDistance * centreDistance;
  }
};

class RigidSurface {
 public:
  virtual ~RigidSurface() = default;
  /// True when the normal is continuous (a smoothed surface), so that a frictionless
  /// reaction is along it; false for triangles, whose pseudo-normal jumps at the edges.
  virtual bool continuousNormal() const { return false; }
  /// Thread-safe query.
  virtual SurfaceQuery query(const Eigen::Vector3d& x) const = 0;
  /// The same answer as query(x), computed from `cache` while x stays within its reach and
  /// refreshing it otherwise. Thread-safe for distinct caches. Default: no caching.
  virtual SurfaceQuery queryCached(const Eigen::Vector3d& x, SurfaceQueryCache& cache) const {
    (void)cache;
    return query(x);
  }
  /// The query against the level set {signedDistance = level} (a node kept at the level
  /// through its rest position): signedDistance − level, closest point on that level set.
  /// Default: level 0 is query(x); otherwise shifted along the normal (exact where the
  /// closest point of the surface is a facet's interior point).
  virtual SurfaceQuery queryLevel(const Eigen::Vector3d& x, double level) const {
    SurfaceQuery q = query(x);
    if (level == 0) return q;
    q.signedDistance -= level;
    q.closest = x - q.signedDistance * q.normal;
    return q;
  }
  /// queryLevel with a cache (queryCached's for level 0).
  virtual SurfaceQuery queryLevelCached(const Eigen::Vector3d& x, double level, SurfaceQueryCache& cache) const {
    return level == 0 ? queryCached(x, cache) : queryLevel(x, level);
  }
  /// ∇² of the gap queryLevel(x, level).signedDistance. Default, for a distance field: the
  /// normal's central differences with step delta (which also rounds the jumps of a faceted
  /// surface's normal), symmetrised and projected on the tangent plane (∇²d n = 0).
  virtual Eigen::Matrix3d gapHessian(const Eigen::Vector3d& x, double level, double delta) const {
    Eigen::Matrix3d dn;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d e = delta * Eigen::Vector3d::Unit(j);
      dn.col(j) = (queryLevel(x + e, level).normal - queryLevel(x - e, level).normal) / (2 * delta);
    }
    const Eigen::Vector3d n = queryLevel(x, level).normal;
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
    return P * (0.5 * (dn + dn.transpose())) * P;
  }
};

}  // namespace brainshift
