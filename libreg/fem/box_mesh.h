#pragma once
// Structured tetrahedral meshes of a box, for verification problems and benchmarks.
#include <Eigen/Core>
#include <cstdint>

#include "core/tet_mesh.h"

namespace brainshift {

/// Options of boxMesh(). Each of the nx·ny·nz cells is split into 6 tets around its
/// main diagonal (Kuhn), which is conforming across cells.
struct BoxMeshOptions {
  int nx = 4, ny = 4, nz = 4;                              ///< cells along x, y, z (≥ 1)
  Eigen::Vector3d size = Eigen::Vector3d::Constant(10.0);  ///< edge lengths, mm
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();        ///< corner with the smallest coordinates, mm
  double jitter = 0.0;         ///< random node displacement, fraction of the cell size (≤ 0.2); boundary
                               ///< nodes move only within their face, edges and corners stay put
  std::uint32_t seed = 1;      ///< random seed of the jitter
  int label = 1;               ///< label of every tet
};

/// Box mesh with positively oriented tets and boundary facets computed.
TetMesh boxMesh(const BoxMeshOptions& options);

}  // namespace brainshift
