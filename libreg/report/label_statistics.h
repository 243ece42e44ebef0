#pragma once
// Per-label size and centre of gravity of a labelmap, in physical (LPS) space.
#include <Eigen/Core>
#include <cstddef>
#include <map>
#include <string>

#include "core/image_grid.h"

namespace brainshift {

/// Statistics of one label value.
struct LabelStatistics {
  Label label = 0;                                    ///< label value
  std::size_t voxels = 0;                             ///< voxel count
  double volumeMm3 = 0;                               ///< voxels × voxel volume, mm³
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(); ///< centre of gravity, LPS mm: mean of the voxel centres
};

/// Every non-zero label present in `labels` (ITK LabelImageToShapeLabelMapFilter, so the
/// grid's origin, spacing and direction are honoured).
std::map<Label, LabelStatistics> labelStatistics(const LabelImage& labels);

/// One label; throws InputError naming `label` and `source` (a file name or role such as
/// "intraop labelmap") when it has no voxel.
LabelStatistics labelStatistics(const LabelImage& labels, Label label, const std::string& source);

}  // namespace brainshift
