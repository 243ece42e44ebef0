#include "mesh/surface_projection.h"

#include <Eigen/Geometry>
#include <cmath>
#include <iterator>
#include <map>
#include <utility>

#include "core/error.h"
#include "mesh/aabb_triangles.h"

namespace brainshift {

namespace {
using K = detail::AabbKernel;
using Tree = detail::AabbTree;
}  // namespace

std::vector<SurfaceProjection> projectOntoSurface(const Eigen::Matrix3Xd& points, const TriangleSurface& s) {
  if (s.F.cols() == 0) throw InputError("surface has no triangles");
  const detail::AabbTriangles tris = detail::aabbTriangles(s);
  // Edge use counts: 1 = boundary.
  std::map<std::pair<int, int>, int> uses;
  for (Eigen::Index f = 0; f < s.F.cols(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = s.F(k, f), b = s.F((k + 1) % 3, f);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<char> boundaryVertex(static_cast<std::size_t>(s.V.cols()), 0);
  for (const auto& [e, n] : uses)
    if (n == 1) boundaryVertex[e.first] = boundaryVertex[e.second] = 1;
  Tree tree(tris.begin(), tris.end());
  tree.accelerate_distance_queries();

  std::vector<SurfaceProjection> out(static_cast<std::size_t>(points.cols()));
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::Vector3d x = points.col(i);
    const auto [pt, it] = tree.closest_point_and_primitive(K::Point_3(x[0], x[1], x[2]));
    const Eigen::Index f = it - tris.begin();
    SurfaceProjection& p = out[static_cast<std::size_t>(i)];
    p.closest = Eigen::Vector3d(pt.x(), pt.y(), pt.z());
    p.distance = (x - p.closest).norm();
    // Barycentric coordinates of the closest point: a zero one puts it on the opposite
    // edge; that edge (or a vertex of it) on the rim means x is beyond the surface.
    const Eigen::Vector3d a = s.V.col(s.F(0, f)), b = s.V.col(s.F(1, f)), c = s.V.col(s.F(2, f));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double n2 = n.squaredNorm();
    const double w[3] = {(b - p.closest).cross(c - p.closest).dot(n) / n2,
                         (c - p.closest).cross(a - p.closest).dot(n) / n2,
                         (a - p.closest).cross(b - p.closest).dot(n) / n2};
    const double eps = 1e-7;
    for (int k = 0; k < 3 && !p.onBoundary; ++k) {
      if (w[k] > eps) continue;
      // Zero weight of vertex k: the point is on edge (k+1, k+2).
      const int u = s.F((k + 1) % 3, f), v = s.F((k + 2) % 3, f);
      const bool edgeOnRim = uses.at({std::min(u, v), std::max(u, v)}) == 1;
      // At a vertex (two zero weights) the rim test is on that vertex.
      const bool atVertex = w[(k + 1) % 3] <= eps || w[(k + 2) % 3] <= eps;
      const int vertex = w[(k + 1) % 3] <= eps ? v : u;
      p.onBoundary = atVertex ? boundaryVertex[vertex] != 0 : edgeOnRim;
    }
  }
  return out;
}

std::vector<SurfaceProjection> projectAlongDirection(const Eigen::Matrix3Xd& points, const TriangleSurface& s,
                                                     const Eigen::Vector3d& direction) {
  if (s.F.cols() == 0) throw InputError("surface has no triangles");
  const detail::AabbTriangles tris = detail::aabbTriangles(s);
  Tree tree(tris.begin(), tris.end());
  const Eigen::Vector3d d = direction.normalized();
  std::vector<SurfaceProjection> out(static_cast<std::size_t>(points.cols()));
  std::vector<Tree::Intersection_and_primitive_id<K::Line_3>::Type> hits;
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::Vector3d x = points.col(i);
    SurfaceProjection& p = out[static_cast<std::size_t>(i)];
    p.closest = x;
    p.onBoundary = true;
    hits.clear();
    const K::Line_3 line(K::Point_3(x[0], x[1], x[2]), K::Vector_3(d[0], d[1], d[2]));
    tree.all_intersections(line, std::back_inserter(hits));
    double best = INFINITY;
    for (const auto& h : hits) {
      const K::Point_3* q = boost::get<K::Point_3>(&h.first);
      if (!q) continue;  // a triangle containing the line: its edges' hits are found too
      const Eigen::Vector3d c(q->x(), q->y(), q->z());
      if ((c - x).norm() < best) {
        best = (c - x).norm();
        p.closest = c;
        p.distance = best;
        p.onBoundary = false;
      }
    }
  }
  return out;
}

Eigen::Vector3d meanNormal(const TriangleSurface& s) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < s.F.cols(); ++f)
    n += (s.V.col(s.F(1, f)) - s.V.col(s.F(0, f))).cross(s.V.col(s.F(2, f)) - s.V.col(s.F(0, f)));
  if (!(n.norm() > 0)) throw InputError("surface has no area");
  return n.normalized();
}

double normalCoherence(const TriangleSurface& s) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  double area2 = 0;  // twice the total area, as n is twice the area-weighted normal sum
  for (Eigen::Index f = 0; f < s.F.cols(); ++f) {
    const Eigen::Vector3d c =
        (s.V.col(s.F(1, f)) - s.V.col(s.F(0, f))).cross(s.V.col(s.F(2, f)) - s.V.col(s.F(0, f)));
    n += c;
    area2 += c.norm();
  }
  return area2 > 0 ? n.norm() / area2 : 0.0;
}

}  // namespace brainshift
