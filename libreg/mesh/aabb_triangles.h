#pragma once
// Internal to the mesh layer: a CGAL AABB tree over the triangles of a TriangleSurface
// (triangle i of the tree = column i of surface.F).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <vector>

#include "mesh/surface_io.h"

namespace brainshift::detail {

using AabbKernel = CGAL::Simple_cartesian<double>;
using AabbTriangles = std::vector<AabbKernel::Triangle_3>;
using AabbPrimitive = CGAL::AABB_triangle_primitive<AabbKernel, AabbTriangles::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<AabbKernel, AabbPrimitive>>;

/// The surface's triangles as CGAL triangles, in column order of s.F.
inline AabbTriangles aabbTriangles(const TriangleSurface& s) {
  AabbTriangles tris;
  tris.reserve(static_cast<std::size_t>(s.F.cols()));
  auto P = [&](int v) { return AabbKernel::Point_3(s.V(0, v), s.V(1, v), s.V(2, v)); };
  for (Eigen::Index f = 0; f < s.F.cols(); ++f) tris.emplace_back(P(s.F(0, f)), P(s.F(1, f)), P(s.F(2, f)));
  return tris;
}

}  // namespace brainshift::detail
