#pragma once
// Image files (.nrrd, .nii/.nii.gz, .mha/.mhd) via ITK, geometry (origin, spacing,
// direction) preserved. Files are LPS, as in ITK.
#include <filesystem>

#include "core/image_grid.h"

namespace brainshift {

/// Reads a 3-D scalar image of any numeric pixel type as float.
/// Throws InputError naming the file: missing, unreadable/corrupt, not 3-D, not scalar, empty.
ScalarImage readScalarImage(const std::filesystem::path& path);

/// The geometry (size, spacing, origin, direction) from the image's header alone, without its
/// voxels: for checks before the expensive stages. Throws InputError as readScalarImage does
/// for the header.
ImageGeometry readImageGeometry(const std::filesystem::path& path);

/// Reads a 3-D labelmap. The pixel type must be integer (float labelmaps are refused) and
/// every value in 0..65535. Throws InputError naming the file.
LabelImage readLabelImage(const std::filesystem::path& path);

/// Writes atomically (temporary name, then rename); format from the extension.
/// Throws OutputError naming the file.
void writeScalarImage(const ScalarImage& image, const std::filesystem::path& path);
void writeLabelImage(const LabelImage& image, const std::filesystem::path& path);

}  // namespace brainshift
