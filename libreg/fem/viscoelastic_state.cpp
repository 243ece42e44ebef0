#include "fem/viscoelastic_state.h"

#include <omp.h>

#include "fem/fe_model_data.h"
#include "fem/linear_tet_kernel.h"

namespace brainshift {

namespace {
// Deformation gradient at quadrature point q of mesh element e, and the shape-function
// gradients there (rows ∂N_a/∂X).
Eigen::Matrix3d pointF(const FeModelData& d, int e, int q, const Eigen::Matrix3Xd& u, Eigen::MatrixX3d& dN) {
  const int k = d.kernelOf[e];
  if (d.quadratic()) {
    dN = d.quad.dN[k][q];
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    for (int a = 0; a < 10; ++a) F += u.col(d.quad.node[k][a]) * dN.row(a);
    return F;
  }
  dN = linearGradients(d.lin, k);
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> F;
  kernel::deformationGradient(d.lin, k, u.data(), F.data());
  return F;
}

const OgdenViscoelastic& material(const FeModel& model, const ViscoelasticState& s, std::size_t i) {
  return std::get<OgdenViscoelastic>(model.regions()[s.region[i]].material);
}
}  // namespace

ViscoelasticState makeViscoelasticState(const FeModel& model) {
  ViscoelasticState s;
  s.pointsPerElement = model.isQuadratic() ? 4 : 1;
  for (int e = 0; e < model.elementCount(); ++e) {
    const int r = model.elementRegion(e);
    if (!std::holds_alternative<OgdenViscoelastic>(model.regions()[r].material)) continue;
    s.elements.push_back(e);
    s.region.push_back(r);
  }
  s.point.assign(s.elements.size() * s.pointsPerElement, OgdenViscoelastic::State::Zero());
  return s;
}

void addViscousOverstress(const FeModel& model, const ViscoelasticState& s, const Eigen::Matrix3Xd& u, double dt,
                          Eigen::Matrix3Xd& f) {
  if (s.empty()) return;
  const FeModelData& d = model.data();
  const int nq = s.pointsPerElement, nn = d.quadratic() ? 10 : 4;
  const double w = 1.0 / nq;  // equal-weight rules (1 and 4 points)
  const int ne = static_cast<int>(s.elements.size());
  // Long-term (relaxed) models, once per region: ΔS = S_step − S∞.
  std::vector<Ogden> relaxed(model.regions().size());
  for (std::size_t i = 0; i < s.elements.size(); ++i) relaxed[s.region[i]] = material(model, s, i).longTerm();
  // Element forces in parallel, scattered serially (no races; not the elastic hot loop).
  std::vector<Eigen::Matrix<double, 3, 10>> fe(static_cast<std::size_t>(ne));
#pragma omp parallel for schedule(static) num_threads(d.threads)
  for (int i = 0; i < ne; ++i) {
    const int e = s.elements[i];
    const OgdenViscoelastic& m = material(model, s, i);
    Eigen::MatrixX3d dN;
    fe[i].setZero();
    for (int q = 0; q < nq; ++q) {
      const Eigen::Matrix3d F = pointF(d, e, q, u, dN);
      const Eigen::Matrix3d C = F.transpose() * F;
      const Eigen::Matrix3d dS = m.stress(C, s.point[static_cast<std::size_t>(i) * nq + q], dt) -
                                 relaxed[s.region[i]].stress(C);
      fe[i].leftCols(nn) += (w * model.elementVolume(e)) * (F * dS) * dN.transpose();
    }
  }
  for (int i = 0; i < ne; ++i) {
    const Eigen::VectorXi nodes = model.elementNodes(s.elements[i]);
    for (int a = 0; a < nn; ++a) f.col(nodes[a]) += fe[i].col(a);
  }
}

void commitViscoelasticState(const FeModel& model, ViscoelasticState& s, const Eigen::Matrix3Xd& u, double dt) {
  const FeModelData& d = model.data();
  const int nq = s.pointsPerElement, ne = static_cast<int>(s.elements.size());
#pragma omp parallel for schedule(static) num_threads(d.threads)
  for (int i = 0; i < ne; ++i) {
    Eigen::MatrixX3d dN;
    for (int q = 0; q < nq; ++q) {
      const Eigen::Matrix3d F = pointF(d, s.elements[i], q, u, dN);
      material(model, s, i).advance(F.transpose() * F, s.point[static_cast<std::size_t>(i) * nq + q], dt);
    }
  }
}

}  // namespace brainshift
