#pragma once
// The gap the brain leaves (under a craniotomy: inside the preop brain, outside the deformed
// one) in a resampling field. d = 0 there would resample preop brain into a space that holds
// fluid or air; instead each gap voxel resamples from just outside the preop brain outline,
// the fluid (CSF) or bone there, so that the field applied as a transform (in Slicer) shows
// what the warped images show.
#include <cstdint>
#include <vector>

#include "core/image_grid.h"
#include "mesh/surface_io.h"

namespace brainshift {

/// Options of fillVacatedGap.
struct VacatedGapOptions {
  double beyondMm = 1.0;  ///< how far outside the outline a gap voxel resamples from, mm
};

/// For every voxel v with vacated[v] (on `field`'s grid), sets d(x) = p + ε n − x: p the
/// point of the preop brain `outline` (a closed triangle surface, e.g. exteriorSurface of
/// the preop mesh) closest to the voxel centre x, n = (p − x)/|p − x| the outward direction
/// (x lies inside the preop brain), ε = beyondMm. At the preop outline the field steps from
/// ε n to d = 0 outside (x → p); at the deformed brain's new surface it is close to the
/// brain's own values. Returns the number of voxels filled.
std::size_t fillVacatedGap(DisplacementImage& field, const std::vector<std::uint8_t>& vacated,
                           const TriangleSurface& outline, const VacatedGapOptions& options = {});

}  // namespace brainshift
