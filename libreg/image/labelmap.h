#pragma once
// Label statistics and checks on labelmaps.
#include <map>
#include <string>
#include <vector>

#include "core/image_grid.h"

namespace brainshift {

/// Voxel count per label value (background 0 included).
std::map<Label, std::size_t> labelVoxelCounts(const LabelImage& labels);

/// Throws InputError naming `source` (file or option) if any of `required` is absent.
void requireLabels(const LabelImage& labels, const std::vector<Label>& required,
                   const std::string& source);

}  // namespace brainshift
