#pragma once
// Displacement fields as files Slicer and ITK load as transforms (DESIGN.md §4):
// ITK .h5 DisplacementFieldTransform and .nrrd with `displacement field type:=resampling`
// and `intent_code:=1006`. Both are written atomically (temporary name, then rename).
// Convention (ITK resampling, Slicer "from parent"): the voxel at LPS point x holds d(x),
// LPS mm, such that x + d(x) is the matching point of the moving (preop) image.
#include <filesystem>

#include "core/image_grid.h"

namespace brainshift {

/// ITK HDF5 transform file holding a DisplacementFieldTransform. Throws OutputError.
void writeDisplacementFieldH5(const DisplacementImage& field, const std::filesystem::path& path);
/// NRRD vector image (3 components per voxel, LPS). Throws OutputError.
void writeDisplacementFieldNrrd(const DisplacementImage& field, const std::filesystem::path& path);
/// Reads either form back: .h5/.hdf5 as an ITK transform file holding one 3-D
/// DisplacementFieldTransform, anything else as an ITK 3-component vector image (.nrrd,
/// .nhdr, .mha). Throws InputError naming the file (missing, corrupt, wrong kind, NaN).
DisplacementImage readDisplacementField(const std::filesystem::path& path);

}  // namespace brainshift
