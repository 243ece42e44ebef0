#include "fem/quadratic_tet_mesh.h"

#include <algorithm>
#include <unordered_map>

#include "fem/tet_shape.h"

namespace brainshift {

QuadraticTetMesh makeQuadratic(const TetMesh& mesh) {
  const int N = mesh.nodeCount(), M = mesh.tetCount();
  QuadraticTetMesh q;
  q.vertexCount = N;
  q.labels = mesh.labels;
  q.tets.resize(10, M);
  std::unordered_map<long long, int> edgeId;
  edgeId.reserve(static_cast<std::size_t>(M) * 2);
  std::vector<std::pair<int, int>> ends;
  for (int t = 0; t < M; ++t) {
    for (int a = 0; a < 4; ++a) q.tets(a, t) = mesh.tets(a, t);
    for (int e = 0; e < 6; ++e) {
      int i = mesh.tets(kTetEdge[e][0], t), j = mesh.tets(kTetEdge[e][1], t);
      if (i > j) std::swap(i, j);
      const long long key = static_cast<long long>(i) * N + j;
      auto [it, inserted] = edgeId.emplace(key, static_cast<int>(ends.size()));
      if (inserted) ends.emplace_back(i, j);
      q.tets(4 + e, t) = N + it->second;
    }
  }
  const int E = static_cast<int>(ends.size());
  q.X.resize(3, N + E);
  q.X.leftCols(N) = mesh.X;
  q.edgeEnds.resize(2, E);
  for (int e = 0; e < E; ++e) {
    q.edgeEnds.col(e) << ends[e].first, ends[e].second;
    q.X.col(N + e) = 0.5 * (mesh.X.col(ends[e].first) + mesh.X.col(ends[e].second));
  }
  return q;
}

}  // namespace brainshift
