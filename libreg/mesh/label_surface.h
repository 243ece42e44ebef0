#pragma once
// The outline of a set of labels in a labelmap as a triangle surface (e.g. the intraop
// brain outline, from an intraop segmentation used as evidence).
#include <set>

#include "core/image_grid.h"
#include "mesh/surface_io.h"

namespace brainshift {

/// Iso-surface at 0.5 of the indicator of `labels`, Gaussian-smoothed with σ = smoothingMm
/// (physical: anisotropic voxels, e.g. 2.5 mm slices, are smoothed alike in mm) by ITK,
/// contoured by VTK's flying edges; LPS mm. Where the labels touch the image border the
/// surface stays open (no faces are invented along the field-of-view's edge).
/// Throws InputError naming `what` when none of the labels is present.
TriangleSurface labelSurface(const LabelImage& image, const std::set<Label>& labels, double smoothingMm,
                             const std::string& what);

}  // namespace brainshift
