#pragma once
// Checks that an image's geometry describes a usable voxel grid before anything builds on it.
#include <string>

#include "core/image_grid.h"

namespace brainshift {

/// Largest entry of |DᵀD − I| accepted for a direction matrix D (orthonormal columns).
constexpr double kDirectionOrthonormalTolerance = 1e-6;

/// Throws InputError naming `source` (a file, or e.g. "labelmap") unless the spacing is
/// finite and > 0 along every axis, the origin finite, and the direction matrix finite and
/// orthonormal to kDirectionOrthonormalTolerance.
void requireUsableGeometry(const ImageGeometry& geometry, const std::string& source);

/// Throws InputError naming both sources when the physical (LPS) boxes of the two grids
/// (voxel corners, axis-aligned) do not overlap: images of one patient in one frame must.
void requireOverlap(const ImageGeometry& a, const std::string& sourceA, const ImageGeometry& b,
                    const std::string& sourceB);

}  // namespace brainshift
