// FeModel::strainEnergy and FeModel::stiffnessBound: element-wise evaluations that are
// not on the hot path (line searches, time-step checks, verification).
#include <omp.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "fem/fe_model.h"
#include "fem/fe_model_data.h"
#include "fem/linear_tet_kernel.h"
#include "fem/tet_shape.h"
#include "materials/isochoric_split.h"

namespace brainshift {

namespace {
// Energy density W(F) of a kernel material, and its volumetric part U(J).
double energyDensity(const KernelMaterial& m, const Eigen::Matrix3d& F) {
  return std::visit(
      [&](const auto& x) -> double {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, LinearElastic>) {
          return x.energy(0.5 * (F + F.transpose()) - Eigen::Matrix3d::Identity());
        } else {
          return x.energy(F.transpose() * F);
        }
      },
      m);
}

Eigen::Matrix3d linearF(const LinearTetData& g, int k, const Eigen::Matrix3Xd& u) {
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> F;
  kernel::deformationGradient(g, k, u.data(), F.data());
  return F;
}
}  // namespace

double FeModel::strainEnergy(const Eigen::Matrix3Xd& u) const {
  const FeModelData& d = *data_;
  const int M = d.elementCount();
  double total = 0;
  if (!d.quadratic()) {
    const bool averaged = d.formulation == TetFormulation::NodalAveragedPressure;
    std::vector<double> slotSum(static_cast<std::size_t>(d.slotCount), 0.0);
    for (int k = 0; k < M; ++k) {
      const KernelRegion& reg = d.regions[d.elementRegion[d.schedule.order[k]]];
      const Eigen::Matrix3d F = linearF(d.lin, k, u);
      const double J = F.determinant();
      double W = energyDensity(reg.material, F);
      if (averaged && reg.kappa > 0) {
        W -= volumetricEnergy(J, reg.kappa);
        for (int c = 0; c < 4; ++c) slotSum[d.lin.slot[c][k]] += d.lin.V0[k] * J;
      }
      total += d.lin.V0[k] * W;
    }
    if (averaged) {
      // Σ_s (V_s/4) U(J_s) with the region's κ
      std::vector<double> slotKappa(static_cast<std::size_t>(d.slotCount), 0.0);
      for (int k = 0; k < M; ++k)
        for (int c = 0; c < 4; ++c)
          slotKappa[d.lin.slot[c][k]] = d.regions[d.elementRegion[d.schedule.order[k]]].kappa;
      for (int s = 0; s < d.slotCount; ++s)
        total += 0.25 * d.slotVolume[s] * volumetricEnergy(slotSum[s] / d.slotVolume[s], slotKappa[s]);
    }
    return total;
  }
  const bool meanDil = d.formulation == TetFormulation::QuadraticMeanDilatation;
  for (int k = 0; k < M; ++k) {
    const KernelRegion& reg = d.regions[d.elementRegion[d.schedule.order[k]]];
    Eigen::Matrix<double, 3, 10> Ue;
    for (int a = 0; a < 10; ++a) Ue.col(a) = u.col(d.quad.node[k][a]);
    double Jbar = 0, W = 0;
    for (int q = 0; q < 4; ++q) {
      const Eigen::Matrix3d F = Eigen::Matrix3d::Identity() + Ue * d.quad.dN[k][q];
      const double J = F.determinant();
      W += 0.25 * energyDensity(reg.material, F);
      if (meanDil && reg.kappa > 0) W -= 0.25 * volumetricEnergy(J, reg.kappa);
      Jbar += 0.25 * J;
    }
    if (meanDil && reg.kappa > 0) W += volumetricEnergy(Jbar, reg.kappa);
    total += d.quad.V0[k] * W;
  }
  return total;
}

namespace {
// ‖A − κ cof⊗cof‖_F at F, A = ∂P/∂F: the material part of the stability bound below.
double tangentNorm(const KernelMaterial& mat, double kappa, const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>& F) {
  // One-sided differences (relative error ~1e-6 is ample for a stability bound).
  const double h = 1e-6;
  Eigen::Matrix<double, 9, 9> A;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> P0;
  std::visit([&](const auto& x) { kernel::pk1(x, F.data(), P0.data()); }, mat);
  for (int c = 0; c < 9; ++c) {
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> Fp = F, Pp;
    Fp.data()[c] += h;
    std::visit([&](const auto& x) { kernel::pk1(x, Fp.data(), Pp.data()); }, mat);
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> dP = (Pp - P0) / h;
    A.col(c) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dP.data());
  }
  const Eigen::Matrix3d Fc = F;
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> cof = Fc.determinant() * Fc.inverse().transpose();
  const Eigen::Map<const Eigen::Matrix<double, 9, 1>> cv(cof.data());
  A -= kappa * cv * cv.transpose();
  return A.norm();
}

// One quadrature point of the stability bound: κ Σ_a |cof F ∂N_a|²/m_a + ‖A − κ cof⊗cof‖_F λmax(S).
// atRest: tangentNorm at F = I (the same for every element of a region), or < 0 to evaluate.
template <int K>
double pointBound(const KernelMaterial& mat, double kappa, const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>& F,
                  const Eigen::Matrix<double, K, 3>& D, const Eigen::Matrix<double, K, 1>& m, double lmaxS,
                  double atRest = -1) {
  const Eigen::Matrix3d Fc = F;
  const Eigen::Matrix3d cof = Fc.determinant() * Fc.inverse().transpose();
  double vol = 0;
  for (int a = 0; a < K; ++a) vol += (cof * D.row(a).transpose()).squaredNorm() / m[a];
  return kappa * vol + (atRest >= 0 ? atRest : tangentNorm(mat, kappa, F)) * lmaxS;
}
}  // namespace

void FeModel::stiffnessBound(const Eigen::Matrix3Xd& u, Eigen::VectorXd& out) const {
  StiffnessBoundCache none;
  none.tolerance = -1;  // evaluate every element
  stiffnessBound(u, out, none);
}

void FeModel::stiffnessBound(const Eigen::Matrix3Xd& u, Eigen::VectorXd& out, StiffnessBoundCache& cache) const {
  const FeModelData& d = *data_;
  const int M = d.elementCount();
  if (out.size() != M) out.resize(M);
  const TetQuadrature quad = tetQuadrature4();
  Eigen::Matrix<double, 10, 1> mq;
  mq.head<4>().setConstant(1.0 / 36.0);
  mq.tail<6>().setConstant(4.0 / 27.0);
  const Eigen::Vector4d ml = Eigen::Vector4d::Constant(0.25);
  // The tangent's norm at rest, once per region: the whole bound at u = 0 (DR's setup).
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> I = Eigen::Matrix3d::Identity();
  std::vector<double> restNorm(d.regions.size());
  for (std::size_t r = 0; r < d.regions.size(); ++r) restNorm[r] = tangentNorm(d.regions[r].material, d.regions[r].kappa, I);
  const bool useCache = cache.tolerance >= 0 && !d.quadratic();
  const bool cached = useCache && cache.F.size() == 9 * static_cast<std::size_t>(M);
  if (useCache && !cached) {
    cache.F.assign(9 * static_cast<std::size_t>(M), 0.0);
    cache.bound.assign(static_cast<std::size_t>(M), 0.0);
  }
#pragma omp parallel for schedule(static) num_threads(d.threads)
  for (int k = 0; k < M; ++k) {
    const int region = d.elementRegion[d.schedule.order[k]];
    const KernelRegion& reg = d.regions[region];
    double bound = 0;
    if (d.quadratic()) {
      Eigen::Matrix<double, 3, 10> Ue;
      for (int a = 0; a < 10; ++a) Ue.col(a) = u.col(d.quad.node[k][a]);
      for (int q = 0; q < 4; ++q) {
        const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> F = Eigen::Matrix3d::Identity() + Ue * d.quad.dN[k][q];
        bound += quad.w[q] * pointBound<10>(reg.material, reg.kappa, F, d.quad.dN[k][q], mq, d.lmaxS[4 * k + q]);
      }
    } else {
      Eigen::Matrix<double, 3, 3, Eigen::RowMajor> F;
      kernel::deformationGradient(d.lin, k, u.data(), F.data());
      double* Fc = useCache ? cache.F.data() + 9 * static_cast<std::size_t>(k) : nullptr;
      if (cached) {
        double moved = 0;
        for (int c = 0; c < 9; ++c) moved = std::max(moved, std::abs(F.data()[c] - Fc[c]));
        // The default tolerance (0.03, fe_model.h) is not tighter because on the phantom,
        // between the solver's re-checks, many tets move by more than 0.01 in F: a tighter
        // one re-evaluates most of them and the cache saves little.
        if (moved <= cache.tolerance) {
          out[d.schedule.order[k]] = cache.bound[k];
          continue;
        }
      }
      const Eigen::Matrix<double, 4, 3> D = linearGradients(d.lin, k);
      const bool rest = F.isIdentity(0.0);
      bound = pointBound<4>(reg.material, reg.kappa, F, D, ml, d.lmaxS[k], rest ? restNorm[region] : -1.0);
      if (useCache) {
        std::copy(F.data(), F.data() + 9, Fc);
        cache.bound[k] = bound;
      }
    }
    out[d.schedule.order[k]] = bound;
  }
}

}  // namespace brainshift
