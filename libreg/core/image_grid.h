#pragma once
// Plain image data shared by the layers that must not see ITK (mesh, phantom, fem).
// Geometry follows ITK/DICOM: physical point (LPS, mm) = origin + direction · (spacing ⊙ index).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace brainshift {

/// Geometry of a 3-D voxel grid in LPS millimetres.
struct ImageGeometry {
  std::array<int, 3> size{0, 0, 0};                          ///< voxels along i, j, k
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();          ///< LPS position of voxel (0,0,0), mm
  Eigen::Vector3d spacing = Eigen::Vector3d::Ones();         ///< voxel size along i, j, k, mm
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();   ///< columns: LPS unit vectors of i, j, k

  std::size_t voxelCount() const {
    return static_cast<std::size_t>(size[0]) * size[1] * size[2];
  }
  /// Linear index of (i, j, k), i fastest (ITK/NRRD order).
  std::size_t linear(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * size[1] + j) * size[0] + i;
  }
  /// LPS point of a (continuous) index.
  Eigen::Vector3d indexToPhysical(const Eigen::Vector3d& ijk) const {
    return origin + direction * spacing.cwiseProduct(ijk);
  }
  /// Continuous index of an LPS point (direction assumed orthonormal).
  Eigen::Vector3d physicalToIndex(const Eigen::Vector3d& x) const {
    return (direction.transpose() * (x - origin)).cwiseQuotient(spacing);
  }
  double voxelVolume() const { return spacing.prod(); }
};

/// A scalar image: geometry plus voxel values in linear order.
template <class T>
struct Image {
  ImageGeometry geometry;
  std::vector<T> data;  ///< geometry.voxelCount() values, i fastest
};

using Label = std::uint16_t;        ///< label value of a labelmap voxel (0 = background)
using LabelImage = Image<Label>;    ///< segmented labelmap
using ScalarImage = Image<float>;   ///< intensity image (e.g. T1)
/// Vector image of LPS displacements, mm (e.g. a resampling field: voxel at x holds d(x),
/// x + d(x) being the matching point of the moving image).
using DisplacementImage = Image<Eigen::Vector3f>;

}  // namespace brainshift
