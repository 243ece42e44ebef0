#include "fem/tangent_stiffness.h"

#include <Eigen/LU>
#include <omp.h>

#include <algorithm>

#include "fem/element_tangent.h"
#include "fem/fe_model_data.h"
#include "fem/linear_tet_kernel.h"
#include "materials/isochoric_split.h"

namespace brainshift {

namespace {
// Nodes coupled through the nodal averaging patch of every slot (element nodes of the
// slot's elements), per slot.
std::vector<std::vector<int>> slotPatches(const FeModelData& d) {
  std::vector<std::vector<int>> patch(static_cast<std::size_t>(d.slotCount));
  for (int k = 0; k < d.elementCount(); ++k)
    for (int c = 0; c < 4; ++c)
      for (int a = 0; a < 4; ++a) patch[d.lin.slot[c][k]].push_back(d.lin.node[a][k]);
  for (auto& p : patch) {
    std::sort(p.begin(), p.end());
    p.erase(std::unique(p.begin(), p.end()), p.end());
  }
  return patch;
}
}  // namespace

TangentStiffness::TangentStiffness(const FeModel& model, const DofConstraints& dofs, SlotCoupling coupling)
    : model_(model), coupling_(coupling) {
  const FeModelData& d = model.data();
  const int N = d.nodeCount();
  freeOf_.assign(static_cast<std::size_t>(3 * N), -1);
  for (int i = 0; i < 3 * N; ++i)
    if (!dofs.constrained.data()[i]) freeOf_[i] = nFree_++;
  // Node adjacency (both directions), from elements and nodal-averaging patches.
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(N));
  auto couple = [&](const std::vector<int>& nodes) {
    for (int a : nodes)
      for (int b : nodes) adj[a].push_back(b);
  };
  for (int e = 0; e < d.elementCount(); ++e) {
    const Eigen::VectorXi n = model.elementNodes(e);
    couple(std::vector<int>(n.data(), n.data() + n.size()));
  }
  if (d.formulation == TetFormulation::NodalAveragedPressure && coupling == SlotCoupling::Exact)
    for (const auto& p : slotPatches(d)) couple(p);
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  // Lower-triangle pattern on free DOFs, column by column.
  std::vector<Eigen::Triplet<double>> trip;
  for (int n = 0; n < N; ++n)
    for (int i = 0; i < 3; ++i) {
      const int c = freeOf_[3 * n + i];
      if (c < 0) continue;
      for (int m : adj[n])
        for (int j = 0; j < 3; ++j) {
          const int r = freeOf_[3 * m + j];
          if (r >= c) trip.emplace_back(r, c, 0.0);
        }
    }
  K_.resize(nFree_, nFree_);
  K_.setFromTriplets(trip.begin(), trip.end());
  K_.makeCompressed();
  // Parallel assembly (linear tets): the nodes of part t's private elements are t's alone
  // among the private elements, and an entry (r, c) lives in column min(r, c): so part t's
  // private elements write only columns of t's nodes. A slot whose whole patch lies in one
  // part's nodes is that part's too. The slots across parts are split by column range; the
  // interface elements (which touch several parts' nodes) are added serially afterwards.
  parts_ = d.quadratic() ? 1 : std::max(1, d.schedule.threads);
  partSlots_.assign(static_cast<std::size_t>(parts_), {});
  crossSlots_.clear();
  if (!d.quadratic() && d.formulation == TetFormulation::NodalAveragedPressure) {
    // owner[n]: the part whose private elements hold node n (−1: interface elements only)
    std::vector<int> owner(static_cast<std::size_t>(N), parts_ > 1 ? -1 : 0);
    if (parts_ > 1)
      for (int t = 0; t < parts_; ++t)
        for (const auto& r : d.schedule.privateRanges[t])
          for (int k = r.begin; k < r.end; ++k)
            for (int c = 0; c < 4; ++c) owner[d.lin.node[c][k]] = t;
    for (int sl = 0; sl < d.slotCount; ++sl) {
      const int part = owner[d.lin.node[0][d.slotElement[d.slotStart[sl]]]];
      bool one = part >= 0;
      for (int q = d.slotStart[sl]; one && q < d.slotStart[sl + 1]; ++q)
        for (int c = 0; c < 4; ++c) one = one && owner[d.lin.node[c][d.slotElement[q]]] == part;
      if (one) partSlots_[part].push_back(sl);
      else crossSlots_.push_back(sl);
    }
  }
}

void TangentStiffness::add(int r, int c, double v) {
  if (r < c) std::swap(r, c);
  const int* idx = K_.innerIndexPtr();
  const int b = K_.outerIndexPtr()[c], e = K_.outerIndexPtr()[c + 1];
  const int* p = std::lower_bound(idx + b, idx + e, r);
  K_.valuePtr()[p - idx] += v;
}

template <int K>
void TangentStiffness::addElement(const int* nodes, const Eigen::Matrix<double, 3 * K, 3 * K>& Ke) {
  int dof[3 * K];
  for (int a = 0; a < K; ++a)
    for (int i = 0; i < 3; ++i) dof[3 * a + i] = freeOf_[3 * nodes[a] + i];
  for (int q = 0; q < 3 * K; ++q) {
    if (dof[q] < 0) continue;
    for (int p = 0; p < 3 * K; ++p)
      if (dof[p] >= dof[q]) add(dof[p], dof[q], Ke(p, q));
  }
}

void TangentStiffness::assemble(const Eigen::Matrix3Xd& u) {
  const FeModelData& d = model_.data();
  std::fill(K_.valuePtr(), K_.valuePtr() + K_.nonZeros(), 0.0);
  const int M = d.elementCount();
  if (!d.quadratic()) {
    const bool averaged = d.formulation == TetFormulation::NodalAveragedPressure;
    const int nt = parts_;
    std::vector<double> slotJ, slotSum(static_cast<std::size_t>(d.slotCount), 0.0), Je(static_cast<std::size_t>(M));
    std::vector<Eigen::Matrix<double, 12, 1>> gradJ;
    if (averaged) {
      gradJ.resize(static_cast<std::size_t>(M));
#pragma omp parallel for num_threads(nt) schedule(static) if (nt > 1)
      for (int k = 0; k < M; ++k) {
        Eigen::Matrix<double, 3, 3, Eigen::RowMajor> F;
        kernel::deformationGradient(d.lin, k, u.data(), F.data());
        Je[k] = F.determinant();
        gradJ[k] = jacobianGradient<4>(linearGradients(d.lin, k), F);
      }
      for (int k = 0; k < M; ++k)
        for (int c = 0; c < 4; ++c) slotSum[d.lin.slot[c][k]] += d.lin.V0[k] * Je[k];
      slotJ.resize(slotSum.size());
      for (int s = 0; s < d.slotCount; ++s) slotJ[s] = slotSum[s] / d.slotVolume[s];
    }
    auto element = [&](int k) {
      const KernelRegion& reg = d.regions[d.elementRegion[d.schedule.order[k]]];
      Eigen::Matrix<double, 3, 3, Eigen::RowMajor> Fr;
      kernel::deformationGradient(d.lin, k, u.data(), Fr.data());
      const Eigen::Matrix3d F = Fr;
      Eigen::Matrix3d P;
      Matrix9d A;
      stressAndTangent(reg.material, F, P, A);
      if (averaged && reg.kappa > 0) {
        double Jbar = 0;
        for (int c = 0; c < 4; ++c) Jbar += 0.25 * slotJ[d.lin.slot[c][k]];
        const Eigen::Matrix<double, 9, 1> cf = flatten(cofactor(F));
        A += -reg.kappa * cf * cf.transpose() + reg.kappa * (Jbar - F.determinant()) * cofactorDerivative(F);
      }
      const int nodes[4] = {d.lin.node[0][k], d.lin.node[1][k], d.lin.node[2][k], d.lin.node[3][k]};
      Eigen::Matrix<double, 12, 12> Ke = elementStiffness<4>(linearGradients(d.lin, k), A, d.lin.V0[k]);
      if (averaged && reg.kappa > 0 && coupling_ == SlotCoupling::ElementLumped) {
        double w = 0;  // Σ over the element's slots of κ/(4V_s)
        for (int c = 0; c < 4; ++c) w += reg.kappa / (4.0 * d.slotVolume[d.lin.slot[c][k]]);
        Ke += w * d.lin.V0[k] * d.lin.V0[k] * gradJ[k] * gradJ[k].transpose();
      }
      addElement<4>(nodes, Ke);
    };
    // Σ_s κ/(4V_s) g_s g_sᵀ with g_s = Σ_{e∋s} V0_e ∇J_e, one slot at a time: the entries
    // of K's columns [c0, c1).
    auto slot = [&](int s, std::vector<std::pair<int, double>>& v, std::vector<std::pair<int, double>>& merged,
                    int c0, int c1) {
      const int first = d.slotElement[d.slotStart[s]];
      const double kappa = d.regions[d.elementRegion[d.schedule.order[first]]].kappa;  // one region per slot
      if (kappa <= 0) return;
      v.clear();
      for (int q = d.slotStart[s]; q < d.slotStart[s + 1]; ++q) {
        const int k = d.slotElement[q];
        for (int a = 0; a < 4; ++a)
          for (int i = 0; i < 3; ++i) v.emplace_back(3 * d.lin.node[a][k] + i, d.lin.V0[k] * gradJ[k][3 * a + i]);
      }
      std::sort(v.begin(), v.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      merged.clear();  // (free dof, value)
      for (const auto& [dof, val] : v) {
        const int fdof = freeOf_[dof];
        if (fdof < 0) continue;
        if (!merged.empty() && merged.back().first == fdof) merged.back().second += val;
        else merged.emplace_back(fdof, val);
      }
      const double w = kappa / (4.0 * d.slotVolume[s]);
      for (const auto& [c, vc] : merged) {
        if (c < c0 || c >= c1) continue;
        for (const auto& [r, vr] : merged)
          if (r >= c) add(r, c, w * vr * vc);
      }
    };
    const bool slots = averaged && coupling_ == SlotCoupling::Exact;
    // Each part's private elements and slots in parallel (disjoint columns of K), then the rest.
#pragma omp parallel num_threads(nt) if (nt > 1)
    {
      std::vector<std::pair<int, double>> v, merged;
#pragma omp for schedule(static, 1)
      for (int t = 0; t < nt; ++t) {
        if (nt == 1) {
          for (int k = 0; k < M; ++k) element(k);
        } else {
          for (const auto& r : d.schedule.privateRanges[t])
            for (int k = r.begin; k < r.end; ++k) element(k);
        }
        if (slots)
          for (int s : partSlots_[t]) slot(s, v, merged, 0, nFree_);
      }
      // The slots across parts: every thread takes its own share of K's columns of each.
      if (slots) {
        const int t = omp_get_thread_num(), n = omp_get_num_threads();
        const int c0 = static_cast<int>(static_cast<long>(nFree_) * t / n), c1 = static_cast<int>(static_cast<long>(nFree_) * (t + 1) / n);
        for (int s : crossSlots_) slot(s, v, merged, c0, c1);
      }
    }
    if (nt > 1)
      for (int t = 0; t < nt; ++t)
        for (const auto& r : d.schedule.interfaceRanges[t])
          for (int k = r.begin; k < r.end; ++k) element(k);
    return;
  }
  const bool meanDil = d.formulation == TetFormulation::QuadraticMeanDilatation;
  for (int k = 0; k < M; ++k) {
    const KernelRegion& reg = d.regions[d.elementRegion[d.schedule.order[k]]];
    Eigen::Matrix<double, 3, 10> Ue;
    for (int a = 0; a < 10; ++a) Ue.col(a) = u.col(d.quad.node[k][a]);
    Eigen::Matrix<double, 30, 30> Ke = Eigen::Matrix<double, 30, 30>::Zero();
    Eigen::Matrix3d F[4];
    double Jbar = 0;
    for (int q = 0; q < 4; ++q) {
      F[q] = Eigen::Matrix3d::Identity() + Ue * d.quad.dN[k][q];
      Jbar += 0.25 * F[q].determinant();
    }
    Eigen::Matrix<double, 30, 1> gbar = Eigen::Matrix<double, 30, 1>::Zero();
    for (int q = 0; q < 4; ++q) {
      Eigen::Matrix3d P;
      Matrix9d A;
      stressAndTangent(reg.material, F[q], P, A);
      if (meanDil && reg.kappa > 0) {
        const Eigen::Matrix<double, 9, 1> cf = flatten(cofactor(F[q]));
        A += -reg.kappa * cf * cf.transpose() + reg.kappa * (Jbar - F[q].determinant()) * cofactorDerivative(F[q]);
        gbar += 0.25 * jacobianGradient<10>(d.quad.dN[k][q], F[q]);
      }
      Ke += elementStiffness<10>(d.quad.dN[k][q], A, 0.25 * d.quad.V0[k]);
    }
    if (meanDil && reg.kappa > 0) Ke += reg.kappa * d.quad.V0[k] * gbar * gbar.transpose();
    addElement<10>(d.quad.node[k].data(), Ke);
  }
}

}  // namespace brainshift
