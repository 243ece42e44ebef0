#pragma once
// Synthetic labelmaps for the report tests: balls rasterised on (possibly oblique) grids.
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <string>

#include "core/image_grid.h"

namespace brainshift::test {

/// A grid rotated by `degrees` about the axis (1, 2, 3), anisotropic spacing, centred
/// roughly on `centre`.
inline ImageGeometry obliqueGrid(const Eigen::Vector3d& centre, int n = 48, double degrees = 25,
                                 Eigen::Vector3d spacing = {1.0, 1.1, 0.9}) {
  ImageGeometry g;
  g.size = {n, n, n};
  g.spacing = spacing;
  g.direction = Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  g.origin = centre - g.direction * g.spacing.cwiseProduct(Eigen::Vector3d::Constant((n - 1) / 2.0)) +
             Eigen::Vector3d(0.31, -0.17, 0.23);  // centre off the voxel lattice
  return g;
}

inline ImageGeometry axisGrid(const Eigen::Vector3d& origin, int n, double spacing = 1.0) {
  ImageGeometry g;
  g.size = {n, n, n};
  g.origin = origin;
  g.spacing = Eigen::Vector3d::Constant(spacing);
  return g;
}

/// Adds a ball (voxel centres with |x − c| ≤ r) of `label` to `img` (allocated if empty).
inline void addBall(LabelImage& img, const Eigen::Vector3d& c, double r, Label label) {
  const auto& g = img.geometry;
  if (img.data.empty()) img.data.assign(g.voxelCount(), 0);
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        if ((g.indexToPhysical(Eigen::Vector3d(i, j, k)) - c).norm() <= r) img.data[g.linear(i, j, k)] = label;
}

inline LabelImage ball(const ImageGeometry& g, const Eigen::Vector3d& c, double r, Label label = 1) {
  LabelImage img;
  img.geometry = g;
  addBall(img, c, r, label);
  return img;
}

/// A fresh empty directory under the system temp dir.
inline std::filesystem::path scratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("brainshift_report_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// True when `text` contains `part` (for error-message checks).
inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace brainshift::test
