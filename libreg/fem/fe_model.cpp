#include "fem/fe_model.h"

#include <omp.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <map>
#include <sstream>
#include <type_traits>
#include <unordered_map>

#include "core/error.h"
#include "core/thread_count.h"
#include "fem/fe_model_data.h"
#include "fem/quadratic_tet_mesh.h"
#include "fem/tet_shape.h"

namespace brainshift {

namespace {
KernelRegion kernelRegion(const RegionMaterial& r) {
  KernelRegion k;
  k.label = r.label;
  k.density = r.density;
  std::visit(
      [&](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, OgdenViscoelastic>) {
          k.material = m.longTerm();
          k.kappa = m.elastic.kappa;
        } else if constexpr (std::is_same_v<T, LinearElastic>) {
          k.material = m;
          k.kappa = 0;
        } else {
          k.material = m;
          k.kappa = m.kappa;
        }
      },
      r.material);
  return k;
}

// Mass fraction of each node of a 10-node tet under HRZ lumping (vertices 1/36, midsides 4/27).
constexpr double kQuadMassVertex = 1.0 / 36.0, kQuadMassEdge = 4.0 / 27.0;
}  // namespace

FeModel::FeModel(const TetMesh& mesh, const std::vector<RegionMaterial>& regions, const FeModelOptions& options) {
  auto d = std::make_shared<FeModelData>();
  d->formulation = options.formulation;
  d->regionsIn = regions;
  const int M = mesh.tetCount();
  // Automatic thread count: one per 8000 tets, because small meshes run faster on one thread.
  d->threads = options.threads > 0 ? usableThreadCount(options.threads, "FeModelOptions::threads") : std::clamp(M / 8000, 1, omp_get_max_threads());
  if (mesh.labels.size() != M) throw InputError("mesh: labels must have one entry per tet");
  if (M == 0) throw InputError("mesh: no tets");
  std::map<int, int> regionOfLabel;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    if (!regionOfLabel.emplace(regions[r].label, static_cast<int>(r)).second)
      throw InputError("materials: label " + std::to_string(regions[r].label) + " is given twice");
    if (!(regions[r].density > 0))
      throw InputError("materials: density of label " + std::to_string(regions[r].label) + " must be > 0");
    d->regions.push_back(kernelRegion(regions[r]));
  }
  d->elementRegion.resize(M);
  for (int t = 0; t < M; ++t) {
    const auto it = regionOfLabel.find(mesh.labels[t]);
    if (it == regionOfLabel.end())
      throw InputError("materials: label " + std::to_string(mesh.labels[t]) + " (tet " + std::to_string(t) +
                       ") has no material");
    d->elementRegion[t] = it->second;
    const double V = tetVolume(mesh, t);
    if (!(V > 0)) {
      std::ostringstream os;
      os << "mesh: tet " << t << " has non-positive volume " << V << " mm^3 (nodes " << mesh.tets.col(t).transpose()
         << ")";
      throw InputError(os.str());
    }
  }
  // Nodes and connectivity of the chosen formulation.
  Eigen::MatrixXi elems;
  if (d->quadratic()) {
    const QuadraticTetMesh q = makeQuadratic(mesh);
    d->X = q.X;
    d->edgeEnds = q.edgeEnds;
    elems = q.tets;
  } else {
    d->X = mesh.X;
    elems = mesh.tets;
  }
  d->vertexCount = mesh.nodeCount();
  Eigen::Matrix3Xd centroids(3, M);
  for (int t = 0; t < M; ++t)
    centroids.col(t) = 0.25 * (mesh.X.col(mesh.tets(0, t)) + mesh.X.col(mesh.tets(1, t)) +
                               mesh.X.col(mesh.tets(2, t)) + mesh.X.col(mesh.tets(3, t)));
  d->schedule = buildElementSchedule(elems, d->elementRegion, d->nodeCount(), centroids, d->threads);
  d->kernelOf.assign(static_cast<std::size_t>(M), 0);
  for (int k = 0; k < M; ++k) d->kernelOf[d->schedule.order[k]] = k;

  if (!d->quadratic()) {
    auto& g = d->lin;
    for (auto& v : g.node) v.resize(M);
    for (auto& v : g.B) v.resize(M);
    for (auto& v : g.slot) v.resize(M);
    g.V0.resize(M);
    std::unordered_map<long long, int> slotOf;
    for (int k = 0; k < M; ++k) {
      const int t = d->schedule.order[k];
      Eigen::Matrix3d Dm;
      for (int a = 0; a < 3; ++a) Dm.col(a) = mesh.X.col(mesh.tets(a + 1, t)) - mesh.X.col(mesh.tets(0, t));
      const Eigen::Matrix3d Binv = Dm.inverse();  // row a = ∂N_{a+1}/∂X
      for (int c = 0; c < 4; ++c) g.node[c][k] = mesh.tets(c, t);
      for (int a = 0; a < 3; ++a)
        for (int J = 0; J < 3; ++J) g.B[3 * a + J][k] = Binv(a, J);
      g.V0[k] = Dm.determinant() / 6.0;
      // (node, region) slots for nodal averaging
      const int r = d->elementRegion[t];
      for (int c = 0; c < 4; ++c) {
        const long long key = static_cast<long long>(mesh.tets(c, t)) * static_cast<long long>(regions.size()) + r;
        auto [it, inserted] = slotOf.emplace(key, d->slotCount);
        if (inserted) {
          ++d->slotCount;
          d->slotVolume.push_back(0.0);
          d->slotNode.push_back(mesh.tets(c, t));
        }
        g.slot[c][k] = it->second;
        d->slotVolume[it->second] += g.V0[k];
      }
    }
    // slot → elements (CSR), for the race-free gather of the averaged J
    d->slotStart.assign(static_cast<std::size_t>(d->slotCount) + 1, 0);
    for (int k = 0; k < M; ++k)
      for (int c = 0; c < 4; ++c) ++d->slotStart[g.slot[c][k] + 1];
    for (int s = 0; s < d->slotCount; ++s) d->slotStart[s + 1] += d->slotStart[s];
    d->slotElement.resize(static_cast<std::size_t>(4) * M);
    std::vector<int> fill(d->slotStart.begin(), d->slotStart.end() - 1);
    for (int k = 0; k < M; ++k)
      for (int c = 0; c < 4; ++c) d->slotElement[fill[g.slot[c][k]]++] = k;
  } else {
    auto& g = d->quad;
    g.node.resize(M);
    g.dN.resize(M);
    g.V0.resize(M);
    const TetQuadrature quad = tetQuadrature4();
    for (int k = 0; k < M; ++k) {
      const int t = d->schedule.order[k];
      for (int a = 0; a < 10; ++a) g.node[k][a] = elems(a, t);
      Eigen::Matrix3d Dm;
      for (int a = 0; a < 3; ++a) Dm.col(a) = mesh.X.col(mesh.tets(a + 1, t)) - mesh.X.col(mesh.tets(0, t));
      const Eigen::Matrix3d Binv = Dm.inverse();
      g.V0[k] = Dm.determinant() / 6.0;
      // ∂L/∂X: rows of Binv for L1..L3, L0 = 1 − ΣL
      Eigen::Matrix<double, 4, 3> dL;
      dL.row(0) = -Binv.colwise().sum();
      dL.bottomRows<3>() = Binv;
      for (int q = 0; q < 4; ++q) g.dN[k][q] = quadraticShapeBaryGradient(quad.L[q]) * dL;
    }
  }
  // λmax(Σ_a ∂N_a ∂N_aᵀ / m_a) per element and quadrature point (stiffnessBound)
  const int nq = d->quadratic() ? 4 : 1;
  d->lmaxS.resize(static_cast<std::size_t>(M) * nq);
  for (int k = 0; k < M; ++k)
    for (int q = 0; q < nq; ++q) {
      Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
      if (d->quadratic()) {
        for (int a = 0; a < 10; ++a)
          S += d->quad.dN[k][q].row(a).transpose() * d->quad.dN[k][q].row(a) / (a < 4 ? kQuadMassVertex : kQuadMassEdge);
      } else {
        const Eigen::Matrix<double, 4, 3> D = linearGradients(d->lin, k);
        S = 4.0 * D.transpose() * D;
      }
      d->lmaxS[static_cast<std::size_t>(k) * nq + q] = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S).eigenvalues().maxCoeff();
    }
  data_ = d;
}

int FeModel::nodeCount() const { return data_->nodeCount(); }
int FeModel::vertexCount() const { return data_->vertexCount; }
int FeModel::elementCount() const { return data_->elementCount(); }
const Eigen::Matrix3Xd& FeModel::referencePositions() const { return data_->X; }
TetFormulation FeModel::formulation() const { return data_->formulation; }
bool FeModel::isQuadratic() const { return data_->quadratic(); }
const Eigen::Matrix2Xi& FeModel::edgeEnds() const { return data_->edgeEnds; }
const std::vector<RegionMaterial>& FeModel::regions() const { return data_->regionsIn; }
int FeModel::elementRegion(int e) const { return data_->elementRegion[e]; }

ForceWorkspace FeModel::makeWorkspace() const {
  ForceWorkspace ws;
  ws.slotJ.assign(static_cast<std::size_t>(data_->slotCount), 1.0);
  const std::size_t ni = static_cast<std::size_t>(data_->schedule.interfaceCount());
  ws.interfaceForce.assign(3 * static_cast<std::size_t>(data_->schedule.nodesPerElement) * ni, 0.0);
  if (data_->formulation == TetFormulation::NodalAveragedPressure) {
    ws.x.assign(3 * static_cast<std::size_t>(nodeCount()), 0.0);
    ws.volume.assign(static_cast<std::size_t>(elementCount()), 0.0);
  }
  return ws;
}

Eigen::VectorXi FeModel::elementNodes(int e) const {
  const int k = data_->kernelOf[e];
  if (data_->quadratic()) return Eigen::Map<const Eigen::Matrix<int, 10, 1>>(data_->quad.node[k].data());
  Eigen::VectorXi n(4);
  for (int c = 0; c < 4; ++c) n[c] = data_->lin.node[c][k];
  return n;
}

Eigen::Vector3d FeModel::referenceCentroid(int e) const {
  const Eigen::VectorXi n = elementNodes(e);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int a = 0; a < 4; ++a) c += referencePositions().col(n[a]);
  return c / 4;
}

double FeModel::elementVolume(int e) const {
  const int k = data_->kernelOf[e];
  return data_->quadratic() ? data_->quad.V0[k] : data_->lin.V0[k];
}

Eigen::VectorXd FeModel::lumpedMass() const {
  Eigen::VectorXd m = Eigen::VectorXd::Zero(nodeCount());
  for (int e = 0; e < elementCount(); ++e) {
    const double mass = data_->regions[data_->elementRegion[e]].density * elementVolume(e);
    const Eigen::VectorXi n = elementNodes(e);
    for (int a = 0; a < n.size(); ++a)
      m[n[a]] += mass * (data_->quadratic() ? (a < 4 ? kQuadMassVertex : kQuadMassEdge) : 0.25);
  }
  return m;
}

Eigen::Matrix3Xd FeModel::gravityLoad(const Eigen::Vector3d& g) const {
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, nodeCount());
  for (int e = 0; e < elementCount(); ++e) {
    const double mass = data_->regions[data_->elementRegion[e]].density * elementVolume(e);
    const Eigen::VectorXi n = elementNodes(e);
    // ∫ N_a dV: V/4 (linear); −V/20 (quadratic vertex), V/5 (quadratic midside)
    for (int a = 0; a < n.size(); ++a)
      f.col(n[a]) += mass * g * (data_->quadratic() ? (a < 4 ? -0.05 : 0.2) : 0.25);
  }
  return f;
}

}  // namespace brainshift
