#pragma once
// Structures the output grid cuts: their centres of gravity, preop as well as predicted and
// observed, are those of the part in the field of view, and the report says so.
#include <string>
#include <vector>

#include "core/image_grid.h"
#include "core/tet_mesh.h"
#include "report/registration_report.h"

namespace brainshift {

/// For each structure of which less than 98 % lies in the output field of view — the voxels
/// of its label in `warpedLabels` (the preop labels warped onto the output grid) times the
/// voxel volume, against the volume of its tets in `deformed` (the mesh at its solved
/// position; compression is not a crop; structures without tets count as fully visible) —
/// its preop COG becomes that of the preop tissue now in view: the mean of y + d(y) over its
/// voxels y in `warpedLabels`, with `field` the resampling field d on the same grid (y + d(y)
/// is the preop point the voxel shows; the brain's near incompressibility makes the points
/// near-equal in volume). Its predicted and observed shifts and shift error follow. Returns
/// one note per such structure: "<name>: only <N> % of it lies in the output field of view;
/// its centres of gravity are those of that part".
std::vector<std::string> restrictToFieldOfView(std::vector<StructureReport>& structures,
                                               const LabelImage& warpedLabels, const DisplacementImage& field,
                                               const TetMesh& deformed);

}  // namespace brainshift
