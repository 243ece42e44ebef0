#pragma once
// Tetrahedral mesh quality: dihedral angles, radius–edge ratio, volume per label.
#include <Eigen/Core>
#include <map>
#include <string>

#include "core/image_grid.h"
#include "core/tet_mesh.h"

namespace brainshift {

/// Volume of one label in the mesh and in the labelmap it came from.
struct LabelVolume {
  int tets = 0;               ///< tets carrying this label
  double meshMm3 = 0;         ///< Σ tet volumes, mm³
  double voxelMm3 = 0;        ///< voxel count × voxel volume, mm³ (0 when no image was given)
};

/// Mesh quality report (angles in degrees).
struct MeshQuality {
  int nodes = 0;                          ///< node count
  int tets = 0;                           ///< tet count
  int facets = 0;                         ///< boundary + interface triangles
  std::map<int, LabelVolume> perLabel;    ///< per tet label
  double minDihedralDeg = 0;              ///< smallest dihedral angle over all tets
  double maxDihedralDeg = 0;              ///< largest dihedral angle over all tets
  int below5Deg = 0;                      ///< tets with a dihedral angle < 5°
  int below10Deg = 0;                     ///< tets with a dihedral angle < 10°
  double maxRadiusEdge = 0;               ///< max circumradius / shortest edge (regular tet: 0.612)
  double meanRadiusEdge = 0;              ///< mean circumradius / shortest edge
  int invalidTets = 0;                    ///< tets with volume ≤ 1e-9·(mean edge)³ (inverted or flat)
  int worstTet = -1;                      ///< id of the tet with the smallest dihedral angle
};

/// Smallest dihedral angle of each tet, degrees (cell-data "quality" in .vtu files).
Eigen::VectorXd minDihedralPerTet(const TetMesh& mesh);

/// Quality of `mesh`; when `labels` is given, voxel volumes per label are filled in too.
MeshQuality measureQuality(const TetMesh& mesh, const LabelImage* labels = nullptr);

/// Human-readable multi-line report (what `brainshift mesh` prints).
std::string formatQuality(const MeshQuality& q);

}  // namespace brainshift
