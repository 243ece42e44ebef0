#pragma once
// Legacy VTK polydata files (.vtk, "# vtk DataFile Version 2.0 … 5.1", ASCII or BINARY),
// parsed by brainshift itself: VTK 9.1's vtkPolyDataReader dereferences a null stream on
// malformed cell data (found by tests/fuzz), so a bad file would crash the process instead of
// being reported. Reads the points and the polygon and triangle-strip cells; VERTICES, LINES,
// METADATA and dataset FIELD arrays are skipped; POINT_DATA / CELL_DATA end the read.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace brainshift {

/// What a legacy .vtk polydata file holds of a surface.
struct LegacyPolyData {
  std::string title;                          ///< the header's second line (Slicer writes SPACE=RAS|LPS there)
  std::vector<double> points;                 ///< x0 y0 z0 x1 …, the file's coordinates
  std::vector<std::vector<std::int64_t>> polygons;  ///< point ids per polygon
  std::vector<std::vector<std::int64_t>> strips;    ///< point ids per triangle strip
};

/// Parses `path`. Throws InputError naming the file and, where it can, the section and what
/// was expected: not a legacy VTK file, not POLYDATA, a number that is not one, data cut
/// short, an unsupported data type or section. Point ids are not range-checked here.
LegacyPolyData readLegacyVtkPolyData(const std::filesystem::path& path);

}  // namespace brainshift
