#include "manifold_surface.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <vector>

namespace brainshift {
namespace {

struct Dsu {
  std::vector<int> p;
  explicit Dsu(int n) : p(n) { std::iota(p.begin(), p.end(), 0); }
  int find(int x) { return p[x] == x ? x : p[x] = find(p[x]); }
  void unite(int a, int b) { p[find(a)] = find(b); }
};

int cornerOf(const Eigen::Matrix3Xi& F, int f, int v) {
  for (int c = 0; c < 3; ++c)
    if (F(c, f) == v) return 3 * f + c;
  return -1;
}

}  // namespace

TriangleSurface splitNonManifold(const TriangleSurface& s, int* splitEdges, int* splitVertices) {
  const int nf = static_cast<int>(s.F.cols());
  // Faces around each undirected edge (a < b), with +1 when the face runs a→b.
  struct Use { int face, third, sign; };
  std::map<std::pair<int, int>, std::vector<Use>> edges;
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = s.F(c, f), b = s.F((c + 1) % 3, f), t = s.F((c + 2) % 3, f);
      if (a < b) edges[{a, b}].push_back({f, t, +1});
      else edges[{b, a}].push_back({f, t, -1});
    }
  Dsu dsu(3 * nf);
  auto glue = [&](int f, int g, int a, int b) {
    dsu.unite(cornerOf(s.F, f, a), cornerOf(s.F, g, a));
    dsu.unite(cornerOf(s.F, f, b), cornerOf(s.F, g, b));
  };
  int nonManifold = 0;
  for (auto& [e, uses] : edges) {
    const auto [a, b] = e;
    if (uses.size() == 2) {
      glue(uses[0].face, uses[1].face, a, b);
      continue;
    }
    if (uses.size() < 2) continue;  // open edge: left for makeRigidSurface to report
    ++nonManifold;
    // Angle of each face's half-plane about the axis a→b. A face running a→b has its
    // outward normal towards increasing angle, so the solid lies between it and its
    // clockwise neighbour, which runs b→a: glue those two.
    const Eigen::Vector3d A = s.V.col(a), axis = (s.V.col(b) - A).normalized();
    Eigen::Vector3d u0 = s.V.col(uses[0].third) - A;
    u0 = (u0 - u0.dot(axis) * axis).normalized();
    const Eigen::Vector3d w0 = axis.cross(u0);
    std::vector<std::pair<double, int>> order;
    for (int k = 0; k < static_cast<int>(uses.size()); ++k) {
      const Eigen::Vector3d d = s.V.col(uses[k].third) - A;
      order.push_back({std::atan2(d.dot(w0), d.dot(u0)), k});
    }
    std::sort(order.begin(), order.end());
    const int m = static_cast<int>(order.size());
    for (int i = 0; i < m; ++i) {
      const Use& cur = uses[order[i].second];
      const Use& prev = uses[order[(i + m - 1) % m].second];
      if (cur.sign > 0 && prev.sign < 0) glue(cur.face, prev.face, a, b);
    }
  }
  // One vertex per class of glued corners; the first class of a vertex keeps its id.
  TriangleSurface out;
  out.F.resize(3, nf);
  std::vector<int> classId(3 * nf, -1);
  std::vector<char> used(s.V.cols(), 0);
  std::vector<Eigen::Vector3d> extra;
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) {
      const int root = dsu.find(3 * f + c), v = s.F(c, f);
      if (classId[root] < 0) {
        if (!used[v]) {
          used[v] = 1;
          classId[root] = v;
        } else {
          classId[root] = static_cast<int>(s.V.cols() + extra.size());
          extra.push_back(s.V.col(v));
        }
      }
      out.F(c, f) = classId[root];
    }
  out.V.resize(3, s.V.cols() + static_cast<Eigen::Index>(extra.size()));
  out.V.leftCols(s.V.cols()) = s.V;
  for (std::size_t k = 0; k < extra.size(); ++k) out.V.col(s.V.cols() + static_cast<Eigen::Index>(k)) = extra[k];
  if (splitEdges) *splitEdges = nonManifold;
  if (splitVertices) *splitVertices = static_cast<int>(extra.size());
  return out;
}

}  // namespace brainshift
