#pragma once
// Names of label values from a colour table (Slicer .ctbl, FreeSurfer LUT); a .seg.nrrd's
// own segment names come with readSegmentation (image/segmentation_io.h).
#include <filesystem>
#include <map>
#include <string>

#include "core/image_grid.h"

namespace brainshift {

/// Label value → name from a colour table: one "value name R G B [A]" per line (Slicer
/// .ctbl, FreeSurferColorLUT.txt), '#' comments and blank lines skipped. Throws InputError
/// naming the file and line (missing, no entry, value outside 0..65535, a value twice).
std::map<Label, std::string> readColourTable(const std::filesystem::path& path);

}  // namespace brainshift
