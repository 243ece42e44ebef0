// FeModel::internalForce: the Total Lagrangian element loops (linear, nodal-averaged
// pressure, quadratic, quadratic mean dilatation), race-free and parallel.
#include <omp.h>

#include <Eigen/LU>

#include "fem/fe_model.h"
#include "fem/fe_model_data.h"
#include "fem/linear_tet_kernel.h"
#include "fem/tet_shape.h"

namespace brainshift {

namespace {

inline Eigen::Matrix3d cofactor(const Eigen::Matrix3d& F) {
  Eigen::Matrix3d c;
  c << F(1, 1) * F(2, 2) - F(1, 2) * F(2, 1), F(1, 2) * F(2, 0) - F(1, 0) * F(2, 2), F(1, 0) * F(2, 1) - F(1, 1) * F(2, 0),
      F(0, 2) * F(2, 1) - F(0, 1) * F(2, 2), F(0, 0) * F(2, 2) - F(0, 2) * F(2, 0), F(0, 1) * F(2, 0) - F(0, 0) * F(2, 1),
      F(0, 1) * F(1, 2) - F(0, 2) * F(1, 1), F(0, 2) * F(1, 0) - F(0, 0) * F(1, 2), F(0, 0) * F(1, 1) - F(0, 1) * F(1, 0);
  return c;
}

template <class Mat>
void quadraticForces(const Mat& mat, double kappa, bool meanDilatation, const QuadraticTetData& g, int begin, int end,
                     const double* u, double* f, double* fOut, kernel::RangeCheck& chk) {
  const double w = 0.25;  // 4-point rule, equal weights
  for (int k = begin; k < end; ++k) {
    Eigen::Matrix<double, 3, 10> Ue;
    for (int a = 0; a < 10; ++a) Ue.col(a) = Eigen::Map<const Eigen::Vector3d>(u + 3 * g.node[k][a]);
    Eigen::Matrix3d F[4];
    double J[4], Jbar = 0;
    for (int q = 0; q < 4; ++q) {
      F[q] = Eigen::Matrix3d::Identity() + Ue * g.dN[k][q];
      J[q] = F[q].determinant();
      Jbar += w * J[q];
      chk.minJ = std::min(chk.minJ, J[q]);
      if (!(J[q] > 0)) chk.firstBad = std::min(chk.firstBad, k);
    }
    Eigen::Matrix<double, 3, 10> fe = Eigen::Matrix<double, 3, 10>::Zero();
    for (int q = 0; q < 4; ++q) {
      Eigen::Matrix<double, 3, 3, Eigen::RowMajor> Fr = F[q], P;
      kernel::pk1(mat, Fr.data(), P.data());
      if (meanDilatation) P += kappa * (Jbar - J[q]) * cofactor(F[q]);
      fe += (w * g.V0[k]) * P * g.dN[k][q].transpose();
    }
    if (fOut) {
      Eigen::Map<Eigen::Matrix<double, 3, 10>>(fOut + 30 * (k - begin)) = fe;
    } else {
      for (int a = 0; a < 10; ++a) Eigen::Map<Eigen::Vector3d>(f + 3 * g.node[k][a]) += fe.col(a);
    }
  }
}

}  // namespace

ForceCheck FeModel::internalForce(const Eigen::Matrix3Xd& u, Eigen::Matrix3Xd& f, ForceWorkspace& ws) const {
  const FeModelData& d = *data_;
  const ElementSchedule& sch = d.schedule;
  const int N = d.nodeCount();
  if (f.cols() != N) f.resize(3, N);
  const double* U = u.data();
  double* Fo = f.data();
  const bool averaged = d.formulation == TetFormulation::NodalAveragedPressure;
  const bool meanDil = d.formulation == TetFormulation::QuadraticMeanDilatation;
  if (ws.interfaceForce.size() != 3 * static_cast<std::size_t>(sch.nodesPerElement * sch.interfaceCount()) ||
      (averaged && (static_cast<int>(ws.slotJ.size()) != d.slotCount || static_cast<int>(ws.x.size()) != 3 * N ||
                    static_cast<int>(ws.volume.size()) != d.elementCount())))
    ws = makeWorkspace();
  double* slotJ = ws.slotJ.data();
  double* iForce = ws.interfaceForce.data();
  double* vol = ws.volume.data();
  double* Xc = ws.x.data();
  const double* X0 = d.X.data();
  const int* slotStart = d.slotStart.data();
  const int* slotElement = d.slotElement.data();
  const double* slotVolume = d.slotVolume.data();
  const int K = sch.nodesPerElement;
  kernel::RangeCheck total;

#pragma omp parallel num_threads(d.threads)
  {
    const int tid = omp_get_thread_num(), nth = omp_get_num_threads();
    kernel::RangeCheck chk;
    if (averaged) {
#pragma omp for schedule(static)
      for (int i = 0; i < 3 * N; ++i) {
        Fo[i] = 0.0;
        Xc[i] = X0[i] + U[i];
      }
      // The force pass's element split: a thread writes the volumes of the tets it will
      // later compute forces for (the slot sums read across the split).
      for (int p = tid; p < sch.threads; p += nth) {
        for (const auto& r : sch.privateRanges[p]) kernel::linearVolumes(d.lin, r.begin, r.end, Xc, vol);
        for (const auto& r : sch.interfaceRanges[p]) kernel::linearVolumes(d.lin, r.begin, r.end, Xc, vol);
      }
#pragma omp barrier
#pragma omp for schedule(static)
      for (int s = 0; s < d.slotCount; ++s) {
        double v = 0;
        for (int j = slotStart[s]; j < slotStart[s + 1]; ++j) v += vol[slotElement[j]];
        slotJ[s] = v / slotVolume[s];
      }
    } else {
#pragma omp for schedule(static)
      for (int i = 0; i < 3 * N; ++i) Fo[i] = 0.0;
    }
    runElementPass(
        sch, tid, nth,
        [&](const ElementSchedule::Range& r, bool buffered) {
          const KernelRegion& reg = d.regions[r.region];
          double* out = buffered ? iForce + 3 * K * (r.begin - sch.interfaceBegin) : nullptr;
          std::visit(
              [&](const auto& mat) {
                using M = std::decay_t<decltype(mat)>;
                if (d.quadratic()) {
                  quadraticForces(mat, reg.kappa, meanDil, d.quad, r.begin, r.end, U, Fo, out, chk);
                } else if (averaged && reg.kappa > 0) {
                  kernel::linearForces<M, true>(mat, reg.kappa, d.lin, r.begin, r.end, U, Fo, out, slotJ, chk);
                } else {
                  kernel::linearForces<M, false>(mat, 0.0, d.lin, r.begin, r.end, U, Fo, out, slotJ, chk);
                }
              },
              reg.material);
        },
        [&](int row) {
          // Sum in registers: through fn, every add would wait for the previous store.
          double* fn = Fo + 3 * sch.gatherNode[row];
          double s0 = fn[0], s1 = fn[1], s2 = fn[2];
          for (int e = sch.gatherStart[row]; e < sch.gatherStart[row + 1]; ++e) {
            const double* src = iForce + 3 * sch.gatherEntry[e];
            s0 += src[0];
            s1 += src[1];
            s2 += src[2];
          }
          fn[0] = s0;
          fn[1] = s1;
          fn[2] = s2;
        });
#pragma omp critical(brainshift_force_check)
    {
      total.minJ = std::min(total.minJ, chk.minJ);
      total.firstBad = std::min(total.firstBad, chk.firstBad);
    }
  }
  ForceCheck out;
  out.minJ = total.minJ;
  out.invertedElement = total.firstBad == INT_MAX ? -1 : d.schedule.order[total.firstBad];
  return out;
}

}  // namespace brainshift
