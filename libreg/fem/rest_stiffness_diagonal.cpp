// FeModel::restStiffnessDiagonal: diag K at u = 0 in closed form per element (the
// stiffness-scaled masses of dynamic relaxation), without assembling K.
#include <vector>

#include "fem/element_tangent.h"
#include "fem/fe_model.h"
#include "fem/fe_model_data.h"

namespace brainshift {

namespace {
// V0 Σ_JL D_aJ A_(iJ)(iL) D_aL for every node a and component i of one element.
template <int K>
void addElementDiagonal(const Eigen::Matrix<double, K, 3>& D, const Matrix9d& A, double V0, const int* nodes,
                        Eigen::Matrix3Xd& diag) {
  for (int a = 0; a < K; ++a)
    for (int i = 0; i < 3; ++i) {
      const Eigen::RowVector3d d = D.row(a);
      diag(i, nodes[a]) += V0 * d * A.block<3, 3>(3 * i, 3 * i) * d.transpose();
    }
}

// A = ∂P/∂F at F = I, with the volumetric part of a pressure-averaged region removed
// (at rest J̄ = J, so only −κ cof F ⊗ cof F = −κ I ⊗ I remains of that correction).
Matrix9d restTangent(const KernelRegion& reg, bool averaged) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d P;
  Matrix9d A;
  stressAndTangent(reg.material, I, P, A);
  if (averaged && reg.kappa > 0) {
    const Eigen::Matrix<double, 9, 1> cf = flatten(I);
    A -= reg.kappa * cf * cf.transpose();
  }
  return A;
}
}  // namespace

Eigen::Matrix3Xd FeModel::restStiffnessDiagonal() const {
  const FeModelData& d = *data_;
  const int N = d.nodeCount(), M = d.elementCount();
  Eigen::Matrix3Xd diag = Eigen::Matrix3Xd::Zero(3, N);
  const bool averaged = d.formulation == TetFormulation::NodalAveragedPressure ||
                        d.formulation == TetFormulation::QuadraticMeanDilatation;
  std::vector<Matrix9d> A;
  for (const KernelRegion& reg : d.regions) A.push_back(restTangent(reg, averaged));
  auto regionOf = [&](int k) { return d.elementRegion[d.schedule.order[k]]; };
  if (d.quadratic()) {
    for (int k = 0; k < M; ++k) {
      const int r = regionOf(k);
      Eigen::Matrix<double, 30, 1> gbar = Eigen::Matrix<double, 30, 1>::Zero();
      for (int q = 0; q < 4; ++q) {
        addElementDiagonal<10>(d.quad.dN[k][q], A[r], 0.25 * d.quad.V0[k], d.quad.node[k].data(), diag);
        gbar += 0.25 * jacobianGradient<10>(d.quad.dN[k][q], Eigen::Matrix3d::Identity());
      }
      if (averaged && d.regions[r].kappa > 0)  // κ V0 ḡ ḡᵀ
        for (int a = 0; a < 10; ++a)
          for (int i = 0; i < 3; ++i) diag(i, d.quad.node[k][a]) += d.regions[r].kappa * d.quad.V0[k] * gbar[3 * a + i] * gbar[3 * a + i];
    }
    return diag;
  }
  for (int k = 0; k < M; ++k) {
    const int nodes[4] = {d.lin.node[0][k], d.lin.node[1][k], d.lin.node[2][k], d.lin.node[3][k]};
    addElementDiagonal<4>(linearGradients(d.lin, k), A[regionOf(k)], d.lin.V0[k], nodes, diag);
  }
  if (d.formulation != TetFormulation::NodalAveragedPressure) return diag;
  // Slots: κ/(4V_s) (g_s)_(b,i)², g_s = Σ_{e∋s} V0_e ∇_u J_e with ∇_{u_b} J_e = ∂N_b/∂X at rest.
  std::vector<std::pair<int, Eigen::Vector3d>> g;  // (node, entry) of one slot's patch
  for (int s = 0; s < d.slotCount; ++s) {
    g.clear();
    double kappa = 0;
    for (int j = d.slotStart[s]; j < d.slotStart[s + 1]; ++j) {
      const int k = d.slotElement[j];
      kappa = d.regions[regionOf(k)].kappa;
      const Eigen::Matrix<double, 4, 3> D = linearGradients(d.lin, k);
      for (int a = 0; a < 4; ++a) {
        const int n = d.lin.node[a][k];
        auto it = g.begin();
        while (it != g.end() && it->first != n) ++it;
        if (it == g.end()) g.emplace_back(n, d.lin.V0[k] * D.row(a).transpose());
        else it->second += d.lin.V0[k] * D.row(a).transpose();
      }
    }
    if (kappa <= 0) continue;
    const double w = kappa / (4.0 * d.slotVolume[s]);
    for (const auto& [n, v] : g) diag.col(n) += w * v.cwiseProduct(v);
  }
  return diag;
}

}  // namespace brainshift
