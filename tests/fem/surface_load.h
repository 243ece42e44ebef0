#pragma once
// Test helper: traction load on the boundary facets selected by their centroid.
#include <functional>
#include <vector>

#include "fem/surface_load.h"

namespace brainshift::test {

inline Eigen::Matrix3Xd tractionLoad(const FeModel& model, const TetMesh& mesh,
                                     const std::function<bool(const Eigen::Vector3d&)>& select,
                                     const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& traction) {
  std::vector<int> facets;
  for (int f = 0; f < mesh.facets.cols(); ++f) {
    const Eigen::Vector3d c =
        (mesh.X.col(mesh.facets(0, f)) + mesh.X.col(mesh.facets(1, f)) + mesh.X.col(mesh.facets(2, f))) / 3;
    if (select(c)) facets.push_back(f);
  }
  return surfaceTractionLoad(model, mesh, facets, traction);
}

}  // namespace brainshift::test
