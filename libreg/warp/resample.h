#pragma once
// ITK resampling of preop images through a resampling displacement field; the output has
// the field's grid (the intraop geometry).
#include "core/image_grid.h"

namespace brainshift {

enum class Interpolation {
  Linear,   ///< trilinear
  BSpline,  ///< cubic B-spline (may overshoot the input range)
};

/// out(x) = moving(x + d(x)) on field.geometry; points outside `moving` get `defaultValue`.
/// x and d are LPS mm; `moving` may have any grid (origin, spacing, direction): the lookup
/// goes through physical coordinates (itk::ResampleImageFilter + DisplacementFieldTransform).
/// Throws InputError when an image's data does not match its geometry.
ScalarImage resampleImage(const ScalarImage& moving, const DisplacementImage& field,
                          Interpolation interpolation = Interpolation::Linear, float defaultValue = 0.0f);

/// Nearest-neighbour label resampling: every output value is a label of `moving` (or 0 outside).
LabelImage resampleLabels(const LabelImage& moving, const DisplacementImage& field);

}  // namespace brainshift
