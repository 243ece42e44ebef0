#pragma once
// Displacement fields as files Slicer and ITK load as transforms (DESIGN.md §4):
// ITK .h5 DisplacementFieldTransform and .nrrd with `displacement field type:=resampling`
// and `intent_code:=1006`. Both are written atomically (temporary name, then rename).
#include <filesystem>

#include "core/image_grid.h"

namespace brainshift {

/// ITK HDF5 transform file holding a DisplacementFieldTransform. Throws OutputError.
void writeDisplacementFieldH5(const DisplacementImage& field, const std::filesystem::path& path);
/// NRRD vector image (3 components per voxel, LPS). Throws OutputError.
void writeDisplacementFieldNrrd(const DisplacementImage& field, const std::filesystem::path& path);
/// Reads either form back (by extension). Throws InputError naming the file.
DisplacementImage readDisplacementField(const std::filesystem::path& path);

}  // namespace brainshift
