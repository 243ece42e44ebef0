// CGAL AABB tree closest-point queries with angle-weighted pseudo-normals for the sign
// (Bærentzen & Aanæs 2005: the sign of (x − c)·n is exact for a closed manifold when n is
// the face normal, the edge pseudo-normal or the angle-weighted vertex normal of the
// feature that holds the closest point c).
#include "mesh/rigid_surface_aabb.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "core/error.h"

namespace brainshift {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

class AabbSurface final : public RigidSurface {
 public:
  explicit AabbSurface(const TriangleSurface& s) : V_(s.V), F_(s.F) {
    const Eigen::Index nf = F_.cols();
    // Orientation: each undirected edge must be used once in each direction.
    std::map<std::pair<int, int>, int> directed;
    for (Eigen::Index f = 0; f < nf; ++f)
      for (int c = 0; c < 3; ++c) ++directed[{F_(c, f), F_((c + 1) % 3, f)}];
    for (const auto& [e, n] : directed)
      if (n != 1 || !directed.count({e.second, e.first}))
        throw InputError("rigid surface is not closed, manifold and consistently oriented (edge " +
                         std::to_string(e.first) + "-" + std::to_string(e.second) + ")");
    double volume = 0;  // divergence theorem; negative for inward normals
    for (Eigen::Index f = 0; f < nf; ++f)
      volume += V_.col(F_(0, f)).dot(V_.col(F_(1, f)).cross(V_.col(F_(2, f)))) / 6.0;
    if (volume < 0)
      for (Eigen::Index f = 0; f < nf; ++f) std::swap(F_(1, f), F_(2, f));
    // Face normals, angle-weighted vertex normals, edge pseudo-normals (sum of the two faces).
    faceN_.resize(3, nf);
    vertexN_.setZero(3, V_.cols());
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
        edgeN_.try_emplace({std::min(u, v), std::max(u, v)}, Eigen::Vector3d::Zero()).first->second += n;
      }
    }
    tris_.reserve(static_cast<std::size_t>(nf));
    for (Eigen::Index f = 0; f < nf; ++f) {
      auto P = [&](int c) { return K::Point_3(V_(0, F_(c, f)), V_(1, F_(c, f)), V_(2, F_(c, f))); };
      tris_.emplace_back(P(0), P(1), P(2));
    }
    tree_.insert(tris_.begin(), tris_.end());
    tree_.build();
    tree_.accelerate_distance_queries();
  }

  SurfaceQuery query(const Eigen::Vector3d& x) const override {
    const auto [pt, it] = tree_.closest_point_and_primitive(K::Point_3(x[0], x[1], x[2]));
    const Eigen::Index f = it - tris_.begin();
    const Eigen::Vector3d c(pt.x(), pt.y(), pt.z());
    // Barycentric coordinates of c locate the feature (face, edge or vertex) holding it.
    const Eigen::Vector3d a = V_.col(F_(0, f)), b = V_.col(F_(1, f)), d = V_.col(F_(2, f));
    const Eigen::Vector3d n = (b - a).cross(d - a);
    const double area2 = n.squaredNorm();
    double w[3] = {(b - c).cross(d - c).dot(n) / area2, (d - c).cross(a - c).dot(n) / area2, 0};
    w[2] = 1 - w[0] - w[1];
    const double eps = 1e-9;
    int nonzero[3], nz = 0;
    for (int k = 0; k < 3; ++k)
      if (w[k] >= eps) nonzero[nz++] = k;
    const int zeros = 3 - nz;
    Eigen::Vector3d pseudo;
    if (zeros == 0) pseudo = faceN_.col(f);
    else if (zeros == 1) {
      const int u = F_(nonzero[0], f), v = F_(nonzero[1], f);
      pseudo = edgeN_.at({std::min(u, v), std::max(u, v)});
    } else pseudo = vertexN_.col(F_(nonzero[0], f));
    pseudo.normalize();
    SurfaceQuery q;
    q.closest = c;
    q.normal = pseudo;
    const double dist = (x - c).norm();
    q.signedDistance = (x - c).dot(pseudo) > 0 ? dist : -dist;
    return q;
  }

 private:
  Eigen::Matrix3Xd V_;
  Eigen::Matrix3Xi F_;
  Eigen::Matrix3Xd faceN_, vertexN_;
  std::map<std::pair<int, int>, Eigen::Vector3d> edgeN_;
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
