#include "pipeline/result_fields.h"

#include <Eigen/LU>
#include <map>

#include "core/error.h"

namespace brainshift {
namespace {
Eigen::Matrix<double, 6, 1> toVtk6(const Eigen::Matrix3d& t) {
  return (Eigen::Matrix<double, 6, 1>() << t(0, 0), t(1, 1), t(2, 2), t(0, 1), t(1, 2), t(0, 2)).finished();
}
}  // namespace

TetResultFields computeTetFields(const TetMesh& mesh, const Eigen::Matrix3Xd& u,
                                 const std::vector<SceneMaterial>& materials) {
  std::map<int, const Material*> byLabel;
  for (const auto& m : materials)
    for (int l : m.labels) byLabel[l] = &m.material;
  const int nt = mesh.tetCount();
  TetResultFields r;
  r.J.resize(nt);
  r.green.resize(6, nt);
  r.cauchy.resize(6, nt);
  for (int t = 0; t < nt; ++t) {
    const auto it = byLabel.find(mesh.labels[t]);
    if (it == byLabel.end()) throw InputError("tet label " + std::to_string(mesh.labels[t]) + " has no material");
    Eigen::Matrix3d dX, du;
    for (int c = 0; c < 3; ++c) {
      dX.col(c) = mesh.X.col(mesh.tets(c + 1, t)) - mesh.X.col(mesh.tets(0, t));
      du.col(c) = u.col(mesh.tets(c + 1, t)) - u.col(mesh.tets(0, t));
    }
    // Linear tet: ∂u/∂X = [u_a − u_0] [X_a − X_0]⁻¹.
    const Eigen::Matrix3d F = Eigen::Matrix3d::Identity() + du * dX.inverse();
    const double J = F.determinant();
    r.J[t] = J;
    r.green.col(t) = toVtk6(0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity()));
    r.cauchy.col(t) = J > 0 ? toVtk6(firstPiola(*it->second, F) * F.transpose() / J)
                            : Eigen::Matrix<double, 6, 1>::Zero();  // inverted: no stress is meaningful
  }
  return r;
}

}  // namespace brainshift
