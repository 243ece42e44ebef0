#pragma once
// Names of label values from the files a segmentation comes with: a colour table (Slicer
// .ctbl, FreeSurfer LUT) or the segment names of a Slicer .seg.nrrd.
#include <filesystem>
#include <map>
#include <string>

#include "core/image_grid.h"

namespace brainshift {

/// Label value → name from a colour table: one "value name R G B [A]" per line (Slicer
/// .ctbl, FreeSurferColorLUT.txt), '#' comments and blank lines skipped. Throws InputError
/// naming the file and line (missing, no entry, value outside 0..65535, a value twice).
std::map<Label, std::string> readColourTable(const std::filesystem::path& path);

/// Label value → segment name of a Slicer .seg.nrrd (keys SegmentN_Name, SegmentN_LabelValue);
/// empty when the file holds no segment keys (a plain labelmap). Throws InputError naming the
/// file when a segment lacks its label value, or when segments overlap (more than one layer:
/// Slicer then stores a 4-D array, which is not a labelmap).
std::map<Label, std::string> readSegmentNames(const std::filesystem::path& path);

}  // namespace brainshift
