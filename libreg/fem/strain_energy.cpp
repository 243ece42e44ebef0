// FeModel::strainEnergy and FeModel::tangentNorm: element-wise evaluations that are not
// on the hot path (line searches, time-step checks, verification).
#include <omp.h>

#include <Eigen/LU>

#include "fem/fe_model.h"
#include "fem/fe_model_data.h"
#include "fem/linear_tet_kernel.h"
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

Eigen::VectorXd FeModel::tangentNorm(const Eigen::Matrix3Xd& u) const {
  const FeModelData& d = *data_;
  const int M = d.elementCount();
  Eigen::VectorXd out(M);
  const double h = 1e-6;
#pragma omp parallel for schedule(static) num_threads(d.threads)
  for (int k = 0; k < M; ++k) {
    const KernelRegion& reg = d.regions[d.elementRegion[d.schedule.order[k]]];
    const int nq = d.quadratic() ? 4 : 1;
    double worst = 0;
    for (int q = 0; q < nq; ++q) {
      Eigen::Matrix<double, 3, 3, Eigen::RowMajor> F;
      if (d.quadratic()) {
        Eigen::Matrix<double, 3, 10> Ue;
        for (int a = 0; a < 10; ++a) Ue.col(a) = u.col(d.quad.node[k][a]);
        F = Eigen::Matrix3d::Identity() + Ue * d.quad.dN[k][q];
      } else {
        kernel::deformationGradient(d.lin, k, u.data(), F.data());
      }
      double sum = 0;
      for (int c = 0; c < 9; ++c) {
        Eigen::Matrix<double, 3, 3, Eigen::RowMajor> Fp = F, Fm = F, Pp, Pm;
        Fp.data()[c] += h;
        Fm.data()[c] -= h;
        std::visit(
            [&](const auto& mat) {
              kernel::pk1(mat, Fp.data(), Pp.data());
              kernel::pk1(mat, Fm.data(), Pm.data());
            },
            reg.material);
        sum += ((Pp - Pm) / (2 * h)).squaredNorm();
      }
      worst = std::max(worst, std::sqrt(sum));
    }
    out[d.schedule.order[k]] = worst;
  }
  return out;
}

}  // namespace brainshift
