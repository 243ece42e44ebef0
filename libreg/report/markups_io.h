#pragma once
// Slicer point lists: .mrk.json (markups schema v1.0.3, one markup per file) and legacy
// .fcsv. Points are LPS in memory; RAS files are converted by negating x and y.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace brainshift {

/// One control point.
struct MarkupPoint {
  std::string label;                                 ///< displayed label (landmark pairs match on it)
  Eigen::Vector3d lps = Eigen::Vector3d::Zero();     ///< position, LPS mm
  std::string description;                           ///< free text (may be empty)
};

/// A named point list (Slicer "Fiducial" markup).
struct PointList {
  std::string name;                 ///< markup name shown in Slicer
  std::vector<MarkupPoint> points;  ///< control points in file order
};

enum class MarkupsSpace { LPS, RAS };

/// Writes a .mrk.json point list atomically. `space` selects the file's coordinateSystem
/// (positions are converted from LPS). Throws OutputError naming the file.
void writeMarkupsJson(const PointList& list, const std::filesystem::path& path,
                      MarkupsSpace space = MarkupsSpace::LPS);

/// Reads a .mrk.json (first markup; LPS or RAS; only positions, labels, descriptions)
/// or a Slicer 4 .fcsv (RAS unless its header says `# CoordinateSystem = LPS` or `= 1`),
/// by extension. Returns LPS. Throws InputError naming the file (missing, malformed,
/// unknown coordinate system, point without 3 coordinates).
PointList readPointList(const std::filesystem::path& path);

}  // namespace brainshift
