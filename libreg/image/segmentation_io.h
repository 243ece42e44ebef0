#pragma once
// Slicer segmentation files (.seg.nrrd): a labelmap plus per-segment metadata; one or more
// layers (overlapping segments).
#include <array>
#include <filesystem>
#include <functional>
#include <map>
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

/// A segmentation read as one labelmap.
struct Segmentation {
  LabelImage labels;                   ///< one value per voxel
  std::map<Label, std::string> names;  ///< name of each value (empty for a plain labelmap)
  int layers = 1;                      ///< layers of the file (> 1: segments overlapped and were flattened)
};

/// Reads a Slicer .seg.nrrd, or any labelmap (readLabelImage; `names` then empty). A
/// single-layer segmentation keeps its label values. Overlapping segments (a 4-D file, one
/// layer a component) are flattened: each segment gets the value of its order in the file
/// (1, 2, …), and a voxel in several segments takes the one with the highest
/// `priority(name)` (ties: the later segment), e.g. the tumour over the brain painted around
/// it. Throws InputError naming the file (bad segment keys, a layer beyond the file's, a
/// non-integer pixel type).
Segmentation readSegmentation(const std::filesystem::path& path,
                              const std::function<int(const std::string& name)>& priority);

/// Writes `labels` as a single-layer .seg.nrrd with keys Segment<N>_ID/_Name/_Color/
/// _LabelValue/_Layer/_Extent (no Segmentation_Extent), atomically. Segments whose label is
/// absent are skipped; a label value present but not among `segments` gets a segment named
/// "label<N>" (grey). Every segment's _Extent is the layer's common extent (the box of all
/// non-zero voxels), as Slicer's reader crops each segment of a layer to the first one's.
/// Throws OutputError.
void writeSegmentation(const LabelImage& labels, const std::vector<SegmentInfo>& segments,
                       const std::filesystem::path& path);

}  // namespace brainshift
