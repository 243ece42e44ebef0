#pragma once
// Displacement fields as files Slicer and ITK load as transforms (DESIGN.md §4):
// ITK .h5 (Inverse)DisplacementFieldTransform of float precision and .nrrd with
// `displacement field type:=resampling|modeling` and `intent_code:=1006`. Both are written
// atomically (temporary name, then rename).
// Convention (ITK resampling, Slicer "from parent"): the voxel at LPS point x holds d(x),
// LPS mm, such that x + d(x) is the matching point of the moving (preop) image.
#include <filesystem>

#include "core/image_grid.h"

namespace brainshift {

/// Which way a field maps.
enum class FieldDirection {
  Resampling,  ///< x + d(x) is the preop point that moved to intraop x (ITK's convention; for images)
  Modeling,    ///< X + d(X) is where preop point X moved (Slicer's "to parent"; for points, models, tracts)
};

/// ITK HDF5 transform file: a DisplacementFieldTransform (Resampling), or Slicer's
/// InverseDisplacementFieldTransform (Modeling: Slicer reads the field as the transform to
/// parent and moves points by it without inverting it). Throws OutputError.
void writeDisplacementFieldH5(const DisplacementImage& field, const std::filesystem::path& path,
                              FieldDirection direction = FieldDirection::Resampling);
/// NRRD vector image (3 components per voxel, LPS, raw float) with `displacement field
/// type:=resampling` or `:=modeling`. Throws OutputError.
void writeDisplacementFieldNrrd(const DisplacementImage& field, const std::filesystem::path& path,
                                FieldDirection direction = FieldDirection::Resampling);
/// Reads either form back: .h5/.hdf5 as an ITK transform file holding one 3-D
/// (Inverse)DisplacementFieldTransform, anything else as an ITK 3-component vector image
/// (.nrrd, .nhdr, .mha; Modeling when its `displacement field type` says so). `direction`
/// (optional) receives which way it maps. Throws InputError naming the file (missing,
/// corrupt, wrong kind, NaN).
DisplacementImage readDisplacementField(const std::filesystem::path& path, FieldDirection* direction = nullptr);

}  // namespace brainshift
