#include "fem/boundary_conditions.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace brainshift {

namespace {
void checkNode(int node, int vertexCount, const char* what) {
  if (node < 0 || node >= vertexCount)
    throw InputError(std::string("boundary conditions: ") + what + " node " + std::to_string(node) +
                     " is out of range [0, " + std::to_string(vertexCount) + ")");
}
}  // namespace

DofConstraints resolveBoundaryConditions(const FeModel& model, const BoundaryConditions& bc) {
  const int N = model.nodeCount(), V = model.nodeCount();  // all node ids are addressable
  DofConstraints d;
  d.constrained = Eigen::Array<bool, 3, Eigen::Dynamic>::Constant(3, N, false);
  d.value = Eigen::Matrix3Xd::Zero(3, N);
  std::vector<char> kind(static_cast<std::size_t>(V), 0);  // 1 fixed, 2 prescribed
  for (int n : bc.fixedNodes) {
    checkNode(n, V, "fixed");
    if (kind[n] == 2) throw InputError("boundary conditions: node " + std::to_string(n) + " is both fixed and prescribed");
    kind[n] = 1;
    d.constrained.col(n).setConstant(true);
  }
  for (const auto& p : bc.prescribed) {
    checkNode(p.node, V, "prescribed");
    if (kind[p.node] == 1)
      throw InputError("boundary conditions: node " + std::to_string(p.node) + " is both fixed and prescribed");
    if (kind[p.node] == 2)
      throw InputError("boundary conditions: node " + std::to_string(p.node) + " is prescribed twice");
    if (!p.u.allFinite())
      throw InputError("boundary conditions: prescribed displacement of node " + std::to_string(p.node) +
                       " is not finite");
    kind[p.node] = 2;
    for (int c = 0; c < 3; ++c)
      if (p.active[c]) {
        d.constrained(c, p.node) = true;
        d.value(c, p.node) = p.u[c];
      }
  }
  if (!bc.gravity.allFinite()) throw InputError("boundary conditions: gravity is not finite");
  d.load = model.gravityLoad(bc.gravity);
  for (const auto& f : bc.forces) {
    checkNode(f.node, V, "force");
    if (!f.f.allFinite()) throw InputError("boundary conditions: force on node " + std::to_string(f.node) + " is not finite");
    d.load.col(f.node) += f.f;
  }
  if (model.isQuadratic()) {
    const Eigen::Matrix2Xi& ends = model.edgeEnds();
    for (Eigen::Index e = 0; e < ends.cols(); ++e) {
      const int a = ends(0, e), b = ends(1, e), m = model.vertexCount() + static_cast<int>(e);
      if (kind[m] != 0) continue;  // given explicitly
      for (int c = 0; c < 3; ++c)
        if (d.constrained(c, a) && d.constrained(c, b)) {
          d.constrained(c, m) = true;
          d.value(c, m) = 0.5 * (d.value(c, a) + d.value(c, b));
        }
    }
  }
  for (int n = 0; n < N; ++n)
    for (int c = 0; c < 3; ++c)
      if (d.constrained(c, n)) d.constrainedDofs.push_back(3 * n + c);
  if (d.constrainedDofs.empty())
    throw InputError("boundary conditions: no fixed or prescribed node; the static problem has rigid-body modes");
  return d;
}

double maxFreeResidual(const DofConstraints& dofs, double s, const Eigen::Matrix3Xd& fint) {
  double r = 0;
  for (Eigen::Index i = 0; i < fint.size(); ++i)
    if (!dofs.constrained.data()[i]) r = std::max(r, std::abs(s * dofs.load.data()[i] - fint.data()[i]));
  return r;
}

}  // namespace brainshift
