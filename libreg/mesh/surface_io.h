#pragma once
// Triangle surfaces from Slicer/VTK model files, in LPS.
#include <Eigen/Core>
#include <filesystem>

namespace brainshift {

/// Which coordinate system a surface file's points are in.
enum class SurfaceSpace {
  FromFile,  ///< the file's own tag (legacy .vtk header "SPACE=…", .vtp FieldData SPACE); LPS when untagged
  LPS,       ///< force LPS
  RAS,       ///< force RAS (converted to LPS by negating x and y)
};

/// A triangulated surface with merged duplicate points.
struct TriangleSurface {
  Eigen::Matrix3Xd V;   ///< 3×N vertices, mm (LPS)
  Eigen::Matrix3Xi F;   ///< 3×T triangles (vertex ids)
};

/// Reads .vtk/.vtp/.stl, triangulates polygons, merges duplicate points, converts to LPS.
/// Throws InputError naming the file: missing, unreadable, unsupported extension, no polygons.
TriangleSurface readSurface(const std::filesystem::path& path, SurfaceSpace space = SurfaceSpace::FromFile);

/// Number of edges that are open (one triangle) or non-manifold (more than two).
int countNonManifoldEdges(const TriangleSurface& s);

}  // namespace brainshift
