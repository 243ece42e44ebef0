#pragma once
// Caveats of the report for structures the output grid cuts: their centres of gravity are
// those of the part in the field of view.
#include <string>
#include <vector>

#include "core/image_grid.h"
#include "core/tet_mesh.h"
#include "report/registration_report.h"

namespace brainshift {

/// One note per structure of which less than 98 % lies in the output field of view: the
/// voxels of its label in `warpedLabels` (the preop labels warped onto the output grid) times
/// the voxel volume, against the volume of its tets in `deformed` (the mesh at its solved
/// position; compression is not a crop). Structures without tets count as fully visible.
/// Text: "<name>: only <N> % of it lies in the output field of view; its centres of gravity
/// are those of that part".
std::vector<std::string> fieldOfViewNotes(const std::vector<StructureReport>& structures,
                                          const LabelImage& warpedLabels, const TetMesh& deformed);

}  // namespace brainshift
