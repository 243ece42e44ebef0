#pragma once
// Shared helpers of the warp tests: oblique grids and voxel positions.
#include <Eigen/Geometry>

#include "core/image_grid.h"

namespace brainshift::test {

/// Grid with a rotation about `axis` by `deg` degrees, anisotropic spacing.
inline ImageGeometry obliqueGrid(std::array<int, 3> size, const Eigen::Vector3d& origin,
                                 const Eigen::Vector3d& spacing, const Eigen::Vector3d& axis, double deg) {
  ImageGeometry g;
  g.size = size;
  g.origin = origin;
  g.spacing = spacing;
  g.direction = Eigen::AngleAxisd(deg * EIGEN_PI / 180.0, axis.normalized()).toRotationMatrix();
  return g;
}

inline Eigen::Vector3d voxelPoint(const ImageGeometry& g, int i, int j, int k) {
  return g.indexToPhysical(Eigen::Vector3d(i, j, k));
}

}  // namespace brainshift::test
