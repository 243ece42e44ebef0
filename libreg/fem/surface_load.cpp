#include "fem/surface_load.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <map>
#include <tuple>

#include "core/error.h"
#include "fem/tet_shape.h"

namespace brainshift {

namespace {
// t(facet, X) integrated against the owning element's shape functions.
Eigen::Matrix3Xd tractionLoad(const FeModel& model, const TetMesh& mesh, const std::vector<int>& facets,
                              const std::function<Eigen::Vector3d(int, const Eigen::Vector3d&)>& traction) {
  std::map<std::array<int, 3>, int> owner;  // sorted face vertices → a tet having that face
  constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (int t = 0; t < mesh.tetCount(); ++t)
    for (const auto& f : kFace) {
      std::array<int, 3> k{mesh.tets(f[0], t), mesh.tets(f[1], t), mesh.tets(f[2], t)};
      std::sort(k.begin(), k.end());
      owner.emplace(k, t);
    }
  // Dunavant 6-point rule (degree 4): barycentric (a, b, b) and permutations.
  std::vector<std::pair<Eigen::Vector3d, double>> rule;
  for (const auto& [a, b, w] : {std::tuple{0.108103018168070, 0.445948490915965, 0.223381589678011},
                                std::tuple{0.816847572980459, 0.091576213509771, 0.109951743655322}})
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d l = Eigen::Vector3d::Constant(b);
      l[k] = a;
      rule.emplace_back(l, w);
    }
  Eigen::Matrix3Xd load = Eigen::Matrix3Xd::Zero(3, model.nodeCount());
  for (int f : facets) {
    if (f < 0 || f >= mesh.facets.cols())
      throw InputError("surface load: facet " + std::to_string(f) + " is out of range");
    const int v[3] = {mesh.facets(0, f), mesh.facets(1, f), mesh.facets(2, f)};
    std::array<int, 3> key{v[0], v[1], v[2]};
    std::sort(key.begin(), key.end());
    const auto it = owner.find(key);
    if (it == owner.end()) throw InputError("surface load: facet " + std::to_string(f) + " is not a face of any tet");
    const int t = it->second;
    const Eigen::Vector3d A = mesh.X.col(v[0]), B = mesh.X.col(v[1]), C = mesh.X.col(v[2]);
    const double area = 0.5 * (B - A).cross(C - A).norm();
    const Eigen::VectorXi nodes = model.elementNodes(t);
    for (const auto& [l, w] : rule) {
      Eigen::Vector4d L = Eigen::Vector4d::Zero();  // barycentric coordinates in the tet
      for (int i = 0; i < 3; ++i)
        for (int c = 0; c < 4; ++c)
          if (mesh.tets(c, t) == v[i]) L[c] = l[i];
      const Eigen::Vector3d X = l[0] * A + l[1] * B + l[2] * C;
      const Eigen::Vector3d tr = traction(f, X);
      if (model.isQuadratic()) {
        const Eigen::Matrix<double, 10, 1> N = quadraticShape(L);
        for (int a = 0; a < 10; ++a) load.col(nodes[a]) += w * area * N[a] * tr;
      } else {
        for (int a = 0; a < 4; ++a) load.col(nodes[a]) += w * area * L[a] * tr;
      }
    }
  }
  return load;
}
}  // namespace

Eigen::Matrix3Xd surfaceTractionLoad(const FeModel& model, const TetMesh& mesh, const std::vector<int>& facets,
                                     const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& traction) {
  return tractionLoad(model, mesh, facets, [&](int, const Eigen::Vector3d& X) { return traction(X); });
}

Eigen::Matrix3Xd pressureLoad(const FeModel& model, const TetMesh& mesh, const std::vector<int>& facets, double p) {
  return tractionLoad(model, mesh, facets, [&](int f, const Eigen::Vector3d&) -> Eigen::Vector3d {
    const Eigen::Vector3d A = mesh.X.col(mesh.facets(0, f)), B = mesh.X.col(mesh.facets(1, f)),
                          C = mesh.X.col(mesh.facets(2, f));
    return -p * (B - A).cross(C - A).normalized();
  });
}

}  // namespace brainshift
