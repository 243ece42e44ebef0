#pragma once
// Slicer segmentation files (.seg.nrrd): a labelmap plus per-segment metadata.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/image_grid.h"

namespace brainshift {

/// One segment of a Slicer segmentation.
struct SegmentInfo {
  Label value = 1;                           ///< label value in the labelmap
  std::string name;                          ///< display name, e.g. "tumour"
  std::array<unsigned char, 3> color{128, 128, 128};  ///< RGB 0–255
};

/// Writes `labels` as a single-layer .seg.nrrd with keys Segment<N>_ID/_Name/_Color/
/// _LabelValue/_Layer/_Extent (no Segmentation_Extent), atomically. Segments whose label is
/// absent are skipped; a label value present but not among `segments` gets a segment named
/// "label<N>" (grey). Every segment's _Extent is the layer's common extent (the box of all
/// non-zero voxels), as Slicer's reader crops each segment of a layer to the first one's.
/// Throws OutputError.
void writeSegmentation(const LabelImage& labels, const std::vector<SegmentInfo>& segments,
                       const std::filesystem::path& path);

}  // namespace brainshift
