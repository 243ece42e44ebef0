#pragma once
// Writes a phantom case directory (the preop half of a synthetic case).
#include <filesystem>

#include "phantom.h"

namespace brainshift {

/// Writes into `dir` (created if missing), each file atomically:
///   preop_t1.nrrd            T1-like intensity image (float, LPS)
///   preop_labels.nrrd        labelmap (uint16), values as PhantomLabel
///   preop_labels.seg.nrrd    the same labelmap as a Slicer segmentation with named segments
///   case.json                options used, label table, geometry
///   craniotomy_scene.json    a solve scene (docs/scene.md): a 60 mm patch of cortex above the
///                            tumour sinks 8 mm along the inward normal, the base of the brain fixed
void writePhantomCase(const PhantomCase& phantom, const PhantomOptions& options,
                      const std::filesystem::path& dir);

}  // namespace brainshift
