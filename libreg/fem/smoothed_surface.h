#pragma once
// A C² stand-in for a faceted rigid surface, for contact that Newton can converge on: the
// surface's signed distance d, sampled on a regular grid of spacing s and evaluated as the
// approximating tricubic B-spline of those samples,
//   φ(x) = Σ_{a,b,c=0..3} d_{i−1+a, j−1+b, k−1+c} B_a(t_x) B_b(t_y) B_c(t_z),
// (B_a the uniform cubic B-spline pieces, t the position inside the grid cell). It
// reproduces d where d is affine (on a facet's interior, away from its edges) and rounds
// the kinks d has at the facets' edges and vertices over ~2s, so its gradient (the contact
// normal) turns continuously where the facets' normals jump. |∇φ| = 1 on facets and
// cos(θ/2) ≥ 0.98 across an edge of dihedral angle θ ≤ 20°.
//
// Contact nodes keep the level of φ through their rest position (ContactConstraint::levels):
// the node on the faceted outline is then exactly on its own smooth surface at rest, instead
// of up to the facets' sag inside or outside a single smoothed one.
#include <Eigen/Core>
#include <vector>

#include "core/rigid_surface.h"

namespace brainshift {

struct SmoothedSurfaceOptions {
  double spacing = 2.0;  ///< mm: grid spacing s (the rounding length is ~2s)
  /// mm: |d| is sampled exactly up to this distance from the surface and clamped beyond it
  /// (φ is then exact to the B-spline where |d| < band − 2√3 s); ≥ 4s; ≤ 0: 5s.
  double band = 0;
  int threads = 0;  ///< sampling threads (0: OpenMP's default; clamped to the hardware threads; above kMaxThreads: InputError)
};

/// φ, the tricubic B-spline of the signed distance (positive outside) of `exact`, on a grid
/// covering [lo, hi] plus the band on every side. Outside the grid φ grows by the distance
/// to it. Queries are thread-safe.
class SmoothedSurface final : public RigidSurface {
 public:
  /// Samples `exact` (closed, outward oriented) at the grid nodes within the band of it.
  /// Throws InputError for a spacing ≤ 0, a band < 4 spacings or an empty box.
  SmoothedSurface(const RigidSurface& exact, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                  const SmoothedSurfaceOptions& options = {});

  /// φ(x) and ∇φ(x), and ∇²φ(x) when hessian is not null.
  double evaluate(const Eigen::Vector3d& x, Eigen::Vector3d& gradient, Eigen::Matrix3d* hessian = nullptr) const;

  /// Level 0: signedDistance = φ(x), normal = ∇φ(x) (|∇φ| ≈ 1, not normalised: it is the
  /// gradient of signedDistance, as the contact forces need), closest = the closest point of
  /// the level set φ = 0 (x − closest normal to it there).
  SurfaceQuery query(const Eigen::Vector3d& x) const override;
  /// The same for the level set φ = level: signedDistance = φ(x) − level.
  SurfaceQuery queryLevel(const Eigen::Vector3d& x, double level) const override;
  bool continuousNormal() const override { return true; }
  /// ∇²φ(x), exact.
  Eigen::Matrix3d gapHessian(const Eigen::Vector3d& x, double level, double delta) const override;
  /// Uses the cache only for its clearance test: a point further inside than the Lipschitz
  /// bound of φ allows to reach its level is skipped by SurfaceQueryCache::provablyInside.
  SurfaceQuery queryLevelCached(const Eigen::Vector3d& x, double level, SurfaceQueryCache& cache) const override;

 private:
  Eigen::Vector3d origin_;  // grid node (0,0,0), mm
  double s_ = 1;            // spacing, mm
  Eigen::Array3i n_;        // nodes per axis
  std::vector<double> d_;   // samples (mm), x fastest
  double lipschitz_ = 1;  // bound of |∇φ| (√3: see the constructor)
};

}  // namespace brainshift
