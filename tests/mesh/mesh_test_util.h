#pragma once
// Helpers shared by the mesh tests.
#include <Eigen/Core>

#include "core/tet_mesh.h"

namespace brainshift::test {

/// Volume-weighted centroid of the tets carrying `label`, mm (LPS).
inline Eigen::Vector3d labelCentroid(const TetMesh& m, int label) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double v = 0;
  for (int t = 0; t < m.tetCount(); ++t) {
    if (m.labels[t] != label) continue;
    const double vt = tetVolume(m, t);
    for (int a = 0; a < 4; ++a) c += vt / 4 * m.X.col(m.tets(a, t));
    v += vt;
  }
  return c / v;
}

}  // namespace brainshift::test
