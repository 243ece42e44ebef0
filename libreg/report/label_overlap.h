#pragma once
// Agreement of one label between two labelmaps: Dice and symmetric Hausdorff distances.
#include <string>

#include "core/image_grid.h"

namespace brainshift {

/// Overlap of label ℓ between A (e.g. warped preop) and B (e.g. intraop).
struct LabelOverlap {
  Label label = 0;            ///< label value compared
  double dice = 0;            ///< 2|A∩B| / (|A| + |B|) (itk::LabelOverlapMeasuresImageFilter)
  double hausdorff95Mm = 0;   ///< 95th percentile of the pooled boundary distances ∂A→∂B and ∂B→∂A, mm
  double hausdorffMaxMm = 0;  ///< maximum of the same pooled distances, mm
  double hausdorffItkMm = 0;  ///< itk::HausdorffDistanceImageFilter on the two masks, mm (a cross-check of the max; 0 unless asked for)
  std::size_t boundaryVoxels = 0;  ///< boundary voxels of A plus of B that entered the percentile
};

/// Distances are between voxel centres: a boundary voxel is a voxel of the label with a
/// face neighbour outside it (itk::BinaryContourImageFilter), and its distance to the other
/// surface is |signed Maurer distance| of the other mask, in mm (image spacing honoured).
/// Concentric balls of radii r1, r2 give ≈ |r1 − r2| for both HD95 and HD max.
///
/// If B's grid differs from A's (size, origin, spacing or direction), B is first resampled
/// onto A's grid by nearest neighbour. Throws InputError naming the label and `nameA` or
/// `nameB` when the label has no voxel in that image. `itkCrossCheck` also fills
/// hausdorffItkMm (two more distance maps: about as costly as the rest).
LabelOverlap labelOverlap(const LabelImage& a, const LabelImage& b, Label label, const std::string& nameA,
                          const std::string& nameB, bool itkCrossCheck = true);

/// True when the two grids coincide (size exact, origin/spacing/direction within 1e-6 mm or 1e-6).
bool sameGrid(const ImageGeometry& a, const ImageGeometry& b);

}  // namespace brainshift
