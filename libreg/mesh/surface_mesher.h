#pragma once
// Closed surface model (.vtk/.vtp/.stl, e.g. a Slicer model) → tetrahedral mesh (TetGen).
#include <filesystem>

#include "core/tet_mesh.h"
#include "mesh/surface_io.h"

namespace brainshift {

/// TetGen quality switches.
struct SurfaceMeshOptions {
  double sizeMm = 3.0;                  ///< target edge length; max tet volume = size³/(6√2) (regular tet)
  double radiusEdgeRatio = 1.5;         ///< TetGen -q bound on circumradius / shortest edge
  double minDihedralDeg = 10.0;         ///< TetGen -q minimum dihedral angle, degrees
  int label = 1;                        ///< label given to every tet
  SurfaceSpace space = SurfaceSpace::FromFile;  ///< coordinate system of the input points
};

/// Reads the surface, checks it is a closed triangulated manifold, and tetrahedralises it.
/// Throws InputError naming the file when it is missing, unreadable, empty or not closed.
TetMesh meshSurfaceFile(const std::filesystem::path& surface, const SurfaceMeshOptions& options);

}  // namespace brainshift
