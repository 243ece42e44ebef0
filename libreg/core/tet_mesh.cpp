#include "core/tet_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <numeric>
#include <unordered_map>
#include <vector>

#include "core/morton.h"

namespace brainshift {

double tetVolume(const TetMesh& mesh, int t) {
  const auto& n = mesh.tets.col(t);
  const Eigen::Vector3d a = mesh.X.col(n[1]) - mesh.X.col(n[0]);
  const Eigen::Vector3d b = mesh.X.col(n[2]) - mesh.X.col(n[0]);
  const Eigen::Vector3d c = mesh.X.col(n[3]) - mesh.X.col(n[0]);
  return a.dot(b.cross(c)) / 6.0;
}

namespace {
// Faces of tet (0,1,2,3) ordered so that their normal points out of a positive tet.
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

struct FaceKey {
  std::array<int, 3> v;
  bool operator==(const FaceKey& o) const { return v == o.v; }
};
struct FaceHash {
  std::size_t operator()(const FaceKey& k) const {
    std::size_t h = static_cast<std::size_t>(k.v[0]);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::size_t>(k.v[1]);
    h = h * 0x9E3779B97F4A7C15ull ^ static_cast<std::size_t>(k.v[2]);
    return h;
  }
};
}  // namespace

void computeBoundaryFacets(TetMesh& mesh) {
  const int m = mesh.tetCount();
  // face -> (tet, local face) of its first owner; a second visit pairs them up.
  std::unordered_map<FaceKey, std::pair<int, int>, FaceHash> open;
  open.reserve(static_cast<std::size_t>(m) * 2);
  std::vector<std::array<int, 4>> out;  // tet, face, other label, (unused)
  for (int t = 0; t < m; ++t) {
    for (int f = 0; f < 4; ++f) {
      FaceKey key{{mesh.tets(kFace[f][0], t), mesh.tets(kFace[f][1], t), mesh.tets(kFace[f][2], t)}};
      std::sort(key.v.begin(), key.v.end());
      auto it = open.find(key);
      if (it == open.end()) {
        open.emplace(key, std::make_pair(t, f));
        continue;
      }
      const auto [t0, f0] = it->second;
      open.erase(it);
      const int l0 = mesh.labels[t0], l1 = mesh.labels[t];
      if (l0 == l1) continue;
      if (l0 < l1) out.push_back({t0, f0, l1, 0});
      else out.push_back({t, f, l0, 0});
    }
  }
  for (const auto& [key, tf] : open) out.push_back({tf.first, tf.second, 0, 0});
  // Deterministic order regardless of hash iteration order.
  std::sort(out.begin(), out.end());
  mesh.facets.resize(3, static_cast<Eigen::Index>(out.size()));
  mesh.facetLabels.resize(2, static_cast<Eigen::Index>(out.size()));
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int t = out[i][0], f = out[i][1];
    for (int c = 0; c < 3; ++c) mesh.facets(c, static_cast<Eigen::Index>(i)) = mesh.tets(kFace[f][c], t);
    mesh.facetLabels(0, static_cast<Eigen::Index>(i)) = mesh.labels[t];
    mesh.facetLabels(1, static_cast<Eigen::Index>(i)) = out[i][2];
  }
}

// The element loops gather u and scatter f by node id, so their memory traffic depends on
// how far apart a tet's node ids are; a mesher's own numbering (CGAL's) scatters neighbours
// across the arrays and makes every force pass measurably slower (docs/benchmarks.md).
void sortNodesSpatially(TetMesh& mesh) {
  const std::vector<std::uint64_t> key = mortonKeys(mesh.X);
  std::vector<int> order(key.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  std::vector<int> newId(order.size());
  Eigen::Matrix3Xd X(3, mesh.X.cols());
  for (std::size_t i = 0; i < order.size(); ++i) {
    newId[order[i]] = static_cast<int>(i);
    X.col(static_cast<Eigen::Index>(i)) = mesh.X.col(order[i]);
  }
  mesh.X = std::move(X);
  for (int& n : mesh.tets.reshaped()) n = newId[n];
  for (int& n : mesh.facets.reshaped()) n = newId[n];
}

}  // namespace brainshift
