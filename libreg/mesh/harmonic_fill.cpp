#include "mesh/harmonic_fill.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <queue>

namespace brainshift {

TetMesh subMesh(const TetMesh& mesh, const std::vector<bool>& keepTet, std::vector<int>& nodeOfSub) {
  std::vector<int> subOf(static_cast<std::size_t>(mesh.nodeCount()), -1);
  nodeOfSub.clear();
  int tets = 0;
  for (int t = 0; t < mesh.tetCount(); ++t) {
    if (!keepTet[t]) continue;
    ++tets;
    for (int a = 0; a < 4; ++a) {
      const int n = mesh.tets(a, t);
      if (subOf[n] < 0) {
        subOf[n] = static_cast<int>(nodeOfSub.size());
        nodeOfSub.push_back(n);
      }
    }
  }
  TetMesh s;
  s.X.resize(3, static_cast<Eigen::Index>(nodeOfSub.size()));
  for (std::size_t i = 0; i < nodeOfSub.size(); ++i) s.X.col(static_cast<Eigen::Index>(i)) = mesh.X.col(nodeOfSub[i]);
  s.tets.resize(4, tets);
  s.labels.resize(tets);
  for (int t = 0, k = 0; t < mesh.tetCount(); ++t) {
    if (!keepTet[t]) continue;
    for (int a = 0; a < 4; ++a) s.tets(a, k) = subOf[mesh.tets(a, t)];
    s.labels[k++] = mesh.labels[t];
  }
  computeBoundaryFacets(s);
  return s;
}

void harmonicFill(const TetMesh& mesh, const std::vector<bool>& known, Eigen::Matrix3Xd& u) {
  const int N = mesh.nodeCount();
  std::vector<int> unk(static_cast<std::size_t>(N), -1);
  int n = 0;
  for (int i = 0; i < N; ++i)
    if (!known[i]) unk[i] = n++;
  if (n == 0) return;
  // Unknown nodes reachable from a known one through tet edges (others get 0).
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(N));
  for (int t = 0; t < mesh.tetCount(); ++t)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        const int i = mesh.tets(a, t), j = mesh.tets(b, t);
        if (unk[i] < 0 && unk[j] < 0) continue;
        adj[i].push_back(j);
        adj[j].push_back(i);
      }
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  std::vector<char> reached(static_cast<std::size_t>(N), 0);
  std::queue<int> q;
  for (int i = 0; i < N; ++i)
    if (known[i]) reached[i] = 1, q.push(i);
  while (!q.empty()) {
    const int i = q.front();
    q.pop();
    for (int j : adj[i])
      if (!reached[j]) reached[j] = 1, q.push(j);
  }
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(n, 3);
  for (int i = 0; i < N; ++i) {
    const int r = unk[i];
    if (r < 0) continue;
    if (!reached[i]) {  // isolated: identity row, value 0
      trip.emplace_back(r, r, 1.0);
      continue;
    }
    trip.emplace_back(r, r, static_cast<double>(adj[i].size()));
    for (int j : adj[i]) {
      if (unk[j] >= 0) trip.emplace_back(r, unk[j], -1.0);
      else rhs.row(r) += u.col(j).transpose();
    }
  }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(L);
  const Eigen::MatrixX3d x = solver.solve(rhs);
  for (int i = 0; i < N; ++i)
    if (unk[i] >= 0) u.col(i) = reached[i] ? Eigen::Vector3d(x.row(unk[i]).transpose()) : Eigen::Vector3d::Zero();
}

}  // namespace brainshift
