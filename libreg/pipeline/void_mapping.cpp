#include "pipeline/void_mapping.h"

#include "mesh/harmonic_fill.h"

namespace brainshift {

SolidPart solidPart(const TetMesh& mesh, const std::set<Label>& voids) {
  SolidPart p;
  std::vector<bool> keep(static_cast<std::size_t>(mesh.tetCount()));
  for (int e = 0; e < mesh.tetCount(); ++e) keep[e] = !voids.count(static_cast<Label>(mesh.labels[e]));
  p.solid = subMesh(mesh, keep, p.fullOf);
  p.solidOf.assign(static_cast<std::size_t>(mesh.nodeCount()), -1);
  for (std::size_t i = 0; i < p.fullOf.size(); ++i) p.solidOf[p.fullOf[i]] = static_cast<int>(i);
  return p;
}

int mapToSolid(const SolidPart& part, BoundaryConditions& bc, std::vector<int>& contactNodes) {
  auto remap = [&](std::vector<int>& ids) {
    std::vector<int> out;
    for (int n : ids)
      if (part.solidOf[n] >= 0) out.push_back(part.solidOf[n]);
    ids.swap(out);
  };
  remap(bc.fixedNodes);
  remap(contactNodes);
  std::vector<PrescribedDisplacement> kept;
  for (auto p : bc.prescribed)
    if (part.solidOf[p.node] >= 0) {
      p.node = part.solidOf[p.node];
      kept.push_back(p);
    }
  const int dropped = static_cast<int>(bc.prescribed.size() - kept.size());
  bc.prescribed.swap(kept);
  return dropped;
}

Eigen::Matrix3Xd fillVoids(const TetMesh& mesh, const SolidPart& part, const Eigen::Matrix3Xd& uSolid) {
  Eigen::Matrix3Xd u = Eigen::Matrix3Xd::Zero(3, mesh.nodeCount());
  std::vector<bool> known(static_cast<std::size_t>(mesh.nodeCount()), false);
  for (std::size_t i = 0; i < part.fullOf.size(); ++i) {
    u.col(part.fullOf[i]) = uSolid.col(static_cast<Eigen::Index>(i));
    known[part.fullOf[i]] = true;
  }
  harmonicFill(mesh, known, u);
  return u;
}

}  // namespace brainshift
