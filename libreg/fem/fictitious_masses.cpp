#include "fem/fictitious_masses.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace brainshift {

namespace {
// Nodal masses from element densities ρ_e (mesh order): ρ_e V_e shared ¼ per vertex (linear),
// 1/36 per vertex and 4/27 per midside node (quadratic, HRZ-like).
void nodalMasses(const Eigen::MatrixXi& nodes, const Eigen::VectorXd& volume, int nodeCount, const Eigen::VectorXd& rho,
                 Eigen::VectorXd& mass) {
  mass.setZero(nodeCount);
  const bool quad = nodes.rows() == 10;
  for (Eigen::Index e = 0; e < nodes.cols(); ++e) {
    const double me = rho[e] * volume[e];
    for (Eigen::Index a = 0; a < nodes.rows(); ++a)
      mass[nodes(a, e)] += me * (quad ? (a < 4 ? 1.0 / 36.0 : 4.0 / 27.0) : 0.25);
  }
}

// Stiffness-scaled mass floor per node: s · max_c K_(i,c)(i,c) at rest, with s the 99th
// percentile of mass_i / max_c K_ii over nodes with a free DOF (a few outliers — nodes the
// element bounds made very heavy — do not scale every other node up); empty if unusable.
Eigen::VectorXd stiffnessMassFloor(const FeModel& model, const DofConstraints& dofs, const Eigen::VectorXd& mass) {
  const Eigen::Matrix3Xd D = model.restStiffnessDiagonal();
  const Eigen::VectorXd k = D.colwise().maxCoeff().transpose();
  std::vector<double> ratio;
  for (Eigen::Index i = 0; i < k.size(); ++i)
    if (!dofs.constrained.col(i).all() && k[i] > 0 && std::isfinite(k[i])) ratio.push_back(mass[i] / k[i]);
  if (ratio.empty()) return {};
  const auto q = ratio.begin() + static_cast<long>(0.99 * static_cast<double>(ratio.size() - 1));
  std::nth_element(ratio.begin(), q, ratio.end());
  return (*q * k).cwiseMax(0.0);
}
}  // namespace

FictitiousMasses::FictitiousMasses(const FeModel& model, const DofConstraints& dofs, bool stiffnessFloor,
                                   StiffnessBoundCache& cache)
    : model_(model) {
  // Connectivity and volumes read once: masses are rebuilt at every re-check that raised a density.
  const int M = model.elementCount(), N = model.nodeCount();
  nodes_.resize(model.isQuadratic() ? 10 : 4, M);
  volume_.resize(M);
  for (int e = 0; e < M; ++e) {
    nodes_.col(e) = model.elementNodes(e);
    volume_[e] = model.elementVolume(e);
  }
  model.stiffnessBound(Eigen::Matrix3Xd::Zero(3, N), rho_, cache);
  nodalMasses(nodes_, volume_, N, rho_, mass_);  // element-bound masses (they also set the floor's scale)
  if (stiffnessFloor) floor_ = stiffnessMassFloor(model, dofs, mass_);
  floored_ = floor_.size() == mass_.size();
  if (floored_) mass_ = mass_.cwiseMax(floor_);
  contactFloor_ = Eigen::VectorXd::Zero(N);
  invMass_ = mass_.cwiseInverse();
}

void FictitiousMasses::rebuild() {
  nodalMasses(nodes_, volume_, model_.nodeCount(), rho_, mass_);
  if (floored_) mass_ = mass_.cwiseMax(floor_);
  mass_ = mass_.cwiseMax(contactFloor_);
  invMass_ = mass_.cwiseInverse();
}

void FictitiousMasses::resetToBound(const Eigen::Matrix3Xd& u) {
  model_.stiffnessBound(u, rho_);
  rebuild();
}

bool FictitiousMasses::raiseDensities(const Eigen::VectorXd& need) {
  bool changed = false;
  for (Eigen::Index e = 0; e < rho_.size(); ++e)
    if (need[e] > rho_[e]) {
      rho_[e] = 1.2 * need[e];
      changed = true;
    }
  if (changed) rebuild();
  return changed;
}

bool FictitiousMasses::raiseForContact(const ContactConstraint& contact, const Eigen::Matrix3Xd& u,
                                       const Eigen::Matrix3Xd& f, const Eigen::Matrix3Xd& load,
                                       const Eigen::Matrix3Xd& freeMask, double s, double lmax, double margin, double h,
                                       int threads) {
  const Eigen::Matrix3Xd& X = model_.referencePositions();
  bool raised = false;
  const double delta = 1e-2 * h;  // as Newton's curvature term (unused by a smoothed surface: exact)
  const int nc = static_cast<int>(contact.nodes.size());
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1) reduction(|| : raised)
  for (int kk = 0; kk < nc; ++kk) {
    const std::size_t k = static_cast<std::size_t>(kk);
    const int i = contact.nodes[k];
    const Eigen::Vector3d x = X.col(i) + u.col(i);
    if (!x.allFinite()) continue;
    const SurfaceQuery q = contactQuery(contact, kk, x);
    if (q.signedDistance < -1e-3 * h || !(q.normal.norm() > 0)) continue;  // not touching
    const Eigen::Vector3d n = q.normal.normalized();
    const double p = (s * load.col(i) - f.col(i)).cwiseProduct(freeMask.col(i)).dot(n);  // pushed onto the surface
    if (!(p > 0)) continue;
    const double level = contact.levels.empty() ? 0.0 : contact.levels[k];
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
    const Eigen::Matrix3d H = P * contact.surface->gapHessian(x, level, delta) * P;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(0.5 * (H + H.transpose()), Eigen::EigenvaluesOnly);
    const double need = p * std::max(0.0, es.eigenvalues().maxCoeff()) / q.normal.norm() / (margin * lmax);
    if (std::isfinite(need) && need > mass_[i] && need > contactFloor_[i]) {
      contactFloor_[i] = 1.2 * need;
      raised = true;
    }
  }
  if (raised) rebuild();
  return raised;
}

}  // namespace brainshift
