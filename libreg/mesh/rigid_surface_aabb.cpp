// CGAL AABB tree closest-point queries with angle-weighted pseudo-normals for the sign
// (Bærentzen & Aanæs 2005: the sign of (x − c)·n is exact for a closed manifold when n is
// the face normal, the edge pseudo-normal or the angle-weighted vertex normal of the
// feature that holds the closest point c).
#include "mesh/rigid_surface_aabb.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <vector>

#include "core/error.h"
#include "mesh/aabb_triangles.h"

namespace brainshift {
namespace {

using K = detail::AabbKernel;
using Triangles = detail::AabbTriangles;
using Tree = detail::AabbTree;

class AabbSurface final : public RigidSurface {
 public:
  explicit AabbSurface(const TriangleSurface& s) : V_(s.V), F_(s.F) {
    const Eigen::Index nf = F_.cols();
    // Closed and consistently oriented: each undirected edge used equally often in each
    // direction. Non-manifold edges (two parts of a mesh exterior touching along an edge,
    // used twice each way) are accepted: their pseudo-normal sums all faces around them.
    std::map<std::pair<int, int>, int> directed;
    for (Eigen::Index f = 0; f < nf; ++f)
      for (int c = 0; c < 3; ++c) ++directed[{F_(c, f), F_((c + 1) % 3, f)}];
    for (const auto& [e, n] : directed) {
      const auto back = directed.find({e.second, e.first});
      if (back == directed.end() || back->second != n)
        throw InputError("rigid surface is not closed and consistently oriented (edge " + std::to_string(e.first) +
                         "-" + std::to_string(e.second) + ")");
    }
    double volume = 0;  // divergence theorem; negative for inward normals
    for (Eigen::Index f = 0; f < nf; ++f)
      volume += V_.col(F_(0, f)).dot(V_.col(F_(1, f)).cross(V_.col(F_(2, f)))) / 6.0;
    if (volume < 0)
      for (Eigen::Index f = 0; f < nf; ++f) std::swap(F_(1, f), F_(2, f));
    // Face normals, angle-weighted vertex normals, edge pseudo-normals (sum of the two faces).
    faceN_.resize(3, nf);
    vertexN_.setZero(3, V_.cols());
    std::map<std::pair<int, int>, Eigen::Vector3d> edgeSum;  // sum of the two face normals
    for (Eigen::Index f = 0; f < nf; ++f) {
      const Eigen::Vector3d a = V_.col(F_(0, f)), b = V_.col(F_(1, f)), c = V_.col(F_(2, f));
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      faceN_.col(f) = n;
      const Eigen::Vector3d p[3] = {a, b, c};
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e1 = (p[(k + 1) % 3] - p[k]).normalized(), e2 = (p[(k + 2) % 3] - p[k]).normalized();
        vertexN_.col(F_(k, f)) += std::acos(std::clamp(e1.dot(e2), -1.0, 1.0)) * n;
      }
      for (int k = 0; k < 3; ++k) {
        const int u = F_(k, f), v = F_((k + 1) % 3, f);
        // try_emplace: a default-constructed Eigen vector is uninitialised, not zero.
        edgeSum.try_emplace({std::min(u, v), std::max(u, v)}, Eigen::Vector3d::Zero()).first->second += n;
      }
    }
    edgeN_.resize(3, 3 * nf);
    for (Eigen::Index f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const int u = F_(k, f), v = F_((k + 1) % 3, f);
        const Eigen::Vector3d n = edgeSum.at({std::min(u, v), std::max(u, v)});
        edgeN_.col(3 * f + k) = n.norm() > 1e-12 ? n.normalized() : Eigen::Vector3d(faceN_.col(f));  // folded edge
      }
    for (Eigen::Index v = 0; v < vertexN_.cols(); ++v) vertexN_.col(v).normalize();
    tris_ = detail::aabbTriangles({V_, F_});  // after the orientation fix above
    tree_.insert(tris_.begin(), tris_.end());
    tree_.build();
    tree_.accelerate_distance_queries();
  }

  SurfaceQuery query(const Eigen::Vector3d& x) const override {
    const auto [pt, it] = tree_.closest_point_and_primitive(K::Point_3(x[0], x[1], x[2]));
    const int f = static_cast<int>(it - tris_.begin());
    // Re-derive the closest point on that triangle to learn which feature holds it.
    return finish(x, closestOnTriangle(x, f));
  }

  SurfaceQuery queryCached(const Eigen::Vector3d& x, SurfaceQueryCache& cache) const override {
    if (cache.reach < 0 || (x - cache.centre).squaredNorm() > cache.reach * cache.reach) refresh(x, cache);
    Hit best{};
    best.dist2 = INFINITY;
    for (const int f : cache.triangles) {
      const Hit h = closestOnTriangle(x, f);
      if (h.dist2 < best.dist2) best = h;
    }
    return finish(x, best);
  }

 private:
  // Closest point c on triangle f to x and the feature holding it: the face, edge k
  // (vertices k, k+1) or vertex k (Ericson, Real-Time Collision Detection §5.1.5).
  enum class Feature { Face, Edge, Vertex };
  struct Hit {
    Eigen::Vector3d c;
    double dist2;
    int face, k;
    Feature feature;
  };
  Hit closestOnTriangle(const Eigen::Vector3d& x, int f) const {
    const Eigen::Vector3d a = V_.col(F_(0, f)), b = V_.col(F_(1, f)), c = V_.col(F_(2, f));
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = x - a;
    auto hit = [&](const Eigen::Vector3d& p, Feature ft, int k) { return Hit{p, (x - p).squaredNorm(), f, k, ft}; };
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return hit(a, Feature::Vertex, 0);
    const Eigen::Vector3d bp = x - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return hit(b, Feature::Vertex, 1);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return hit(a + d1 / (d1 - d3) * ab, Feature::Edge, 0);
    const Eigen::Vector3d cp = x - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return hit(c, Feature::Vertex, 2);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return hit(a + d2 / (d2 - d6) * ac, Feature::Edge, 2);
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
      return hit(b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b), Feature::Edge, 1);
    const double den = 1 / (va + vb + vc), v = vb * den, w = vc * den;
    // A face-region point within rounding of an edge or vertex belongs to that feature
    // (the pseudo-normal sign argument needs the right one).
    const double eps = 1e-9, u0 = 1 - v - w;
    const bool z0 = u0 < eps, z1 = v < eps, z2 = w < eps;
    const Eigen::Vector3d p = a + v * ab + w * ac;
    const int zeros = z0 + z1 + z2;
    if (zeros == 0) return hit(p, Feature::Face, 0);
    if (zeros == 1) return hit(p, Feature::Edge, z2 ? 0 : z0 ? 1 : 2);  // edge k joins vertices k, k+1
    return hit(p, Feature::Vertex, !z0 ? 0 : !z1 ? 1 : 2);
  }

  SurfaceQuery finish(const Eigen::Vector3d& x, const Hit& h) const {
    Eigen::Vector3d pseudo;
    switch (h.feature) {
      case Feature::Face: pseudo = faceN_.col(h.face); break;
      case Feature::Edge: pseudo = edgeN_.col(3 * h.face + h.k); break;
      default: pseudo = vertexN_.col(F_(h.k, h.face)); break;
    }
    SurfaceQuery q;
    q.closest = h.c;
    q.normal = pseudo;
    const double dist = std::sqrt(h.dist2);
    q.signedDistance = (x - h.c).dot(pseudo) > 0 ? dist : -dist;
    return q;
  }

  // New cache centred at x: reach grows with the clearance (a node deep inside moves
  // further before it can touch the surface), candidates = triangles meeting the ball of
  // radius |d| + 2·reach.
  void refresh(const Eigen::Vector3d& x, SurfaceQueryCache& cache) const {
    const SurfaceQuery q = query(x);
    const double d = std::abs(q.signedDistance);
    cache.centre = x;
    cache.centreDistance = q.signedDistance;
    cache.reach = kMinReach + 0.25 * d;
    const double R = d + 2 * cache.reach;
    thread_local std::vector<Tree::Primitive_id> ids;
    ids.clear();
    // A box around the ball, not K::Sphere_3: CGAL intersects a Sphere_3 as the sphere's
    // surface only, so triangles entirely inside the ball (small facets next to the node)
    // would be missed and the cached closest point would jump to a farther facet. The box
    // is a solid and a superset of the ball: extra candidates cost little, none are lost.
    tree_.all_intersected_primitives(CGAL::Bbox_3(x[0] - R, x[1] - R, x[2] - R, x[0] + R, x[1] + R, x[2] + R),
                                     std::back_inserter(ids));
    cache.triangles.clear();
    for (const auto& id : ids) cache.triangles.push_back(static_cast<int>(id - tris_.begin()));
  }

  static constexpr double kMinReach = 0.5;  // mm a surface node may move before its candidates are re-gathered
  Eigen::Matrix3Xd V_;
  Eigen::Matrix3Xi F_;
  Eigen::Matrix3Xd faceN_, vertexN_;
  Eigen::Matrix3Xd edgeN_;  // pseudo-normal of edge k of face f at column 3f + k
  Triangles tris_;
  Tree tree_;
};

}  // namespace

std::unique_ptr<RigidSurface> makeRigidSurface(const TriangleSurface& surface) {
  if (surface.F.cols() < 4) throw InputError("rigid surface has fewer than 4 triangles");
  return std::make_unique<AabbSurface>(surface);
}

TriangleSurface exteriorSurface(const TetMesh& mesh) {
  std::vector<int> faces;
  for (Eigen::Index f = 0; f < mesh.facets.cols(); ++f)
    if (mesh.facetLabels(1, f) == 0) faces.push_back(static_cast<int>(f));
  std::map<int, int> remap;
  TriangleSurface s;
  s.F.resize(3, static_cast<Eigen::Index>(faces.size()));
  for (std::size_t k = 0; k < faces.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.facets(c, faces[k]);
      auto [it, fresh] = remap.emplace(v, static_cast<int>(remap.size()));
      s.F(c, static_cast<Eigen::Index>(k)) = it->second;
    }
  s.V.resize(3, static_cast<Eigen::Index>(remap.size()));
  for (const auto& [v, i] : remap) s.V.col(i) = mesh.X.col(v);
  return s;
}

}  // namespace brainshift
