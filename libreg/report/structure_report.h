#pragma once
// Per-structure rows of the report from the preop, warped (predicted) and intraop labelmaps.
#include <string>
#include <utility>
#include <vector>

#include "core/image_grid.h"
#include "report/registration_report.h"

namespace brainshift {

/// A structure to report: its label value and name.
struct StructureSpec {
  Label label = 0;   ///< label value
  std::string name;  ///< display name
};

/// One StructureReport per spec: COGs and volumes (label_statistics.h), the predicted shift;
/// with `intraop`, the observed shift, the difference, Dice and Hausdorff distances of
/// `predicted` against `intraop` (label_overlap.h). `predicted` and `intraop` may be on
/// different grids (intraop is resampled onto predicted's). Throws InputError naming the
/// label and the image ("preop labelmap", …) when a structure has no voxel in one of them.
std::vector<StructureReport> structureReports(const LabelImage& preop, const LabelImage& predicted,
                                              const LabelImage* intraop, const std::vector<StructureSpec>& specs);

}  // namespace brainshift
