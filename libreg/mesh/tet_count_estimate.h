#pragma once
// A prediction of how many tets meshLabelImage makes, cheap enough to refuse sizes that would
// not finish before CGAL is called.
#include <set>
#include <string>

#include "core/image_grid.h"
#include "mesh/image_mesher.h"

namespace brainshift {

/// The predicted tet count and the size that contributes most to it.
struct TetCountEstimate {
  double tets = 0;               ///< predicted tets, all labels and refinement balls
  double largestPartTets = 0;    ///< the largest single contribution
  double largestPartSizeMm = 0;  ///< its cell size, mm
  bool largestPartIsBall = false;  ///< a refinement ball (else a label's size)
  Label largestPartLabel = 0;    ///< its label when not a ball
};

/// Volume of the regular tet with edge a: a³/(6√2), mm³.
double regularTetVolume(double edgeMm);

/// Predicted tet count of meshing the `meshed` labels of `labels` with `options`: each label's
/// voxel volume over regularTetVolume(its size), plus each refinement ball's volume (capped at
/// the meshed volume) over regularTetVolume(the ball's size). Conservative: CGAL's size bounds
/// the circumradius R, a regular tet of circumradius R has edge 1.63 R, and taking the size as
/// the edge predicts 4.3× the tets of regular tets at that size; CGAL's irregular tets bring
/// the margin down, but the prediction stays above the count CGAL makes.
TetCountEstimate estimateTetCount(const LabelImage& labels, const std::set<Label>& meshed,
                                  const ImageMeshOptions& options);

}  // namespace brainshift
