#pragma once
// The warp stage alone (`brainshift warp`) and as register's stage: a solved mesh →
// resampling field on a grid → preop image and labels resampled through it.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/tet_mesh.h"
#include "image/segmentation_io.h"
#include "pipeline/output_staging.h"
#include "warp/mesh_warp.h"
#include "warp/resample.h"

namespace brainshift {

/// What the warp stage produced.
struct WarpResult {
  DisplacementImage field;  ///< resampling field on the output grid (x + d(x) = preop point)
  ScalarImage warped;       ///< preop image resampled through it
  LabelImage warpedLabels;  ///< preop labels resampled (nearest); empty when no labels were given
  MeshWarpReport report;    ///< voxels covered, inverted tets skipped, time
  std::size_t vacatedVoxels = 0;  ///< voxels inside the preop mesh but outside the deformed one (filled by fillVacatedGap)
};

/// Field of `mesh` displaced by `u` (3×nodes, mm) on `grid`; `image` (and `labels` if not
/// null) resampled through it. Voxels the brain vacated (inside the undeformed mesh, outside
/// the deformed one: the gap under a craniotomy) resample from 1 mm outside the preop brain
/// outline (fillVacatedGap: the CSF or bone there, not the preop brain that d = 0 would
/// show), in the field as in the warped image and labels.
WarpResult warpStage(const TetMesh& mesh, const Eigen::Matrix3Xd& u, const ImageGeometry& grid,
                     const ScalarImage& image, const LabelImage* labels, Interpolation interpolation);

/// Segments for the labels in `values`, named from `names` ("label<N>" otherwise), Slicer-like colours.
std::vector<SegmentInfo> segmentInfos(const std::vector<Label>& values, const std::map<Label, std::string>& names);

/// Writes warped_t1.nrrd, warped_labels.nrrd + .seg.nrrd (with labels), displacement_field.h5
/// and displacement_field.nrrd into the staging directory.
void writeWarpOutputs(const WarpResult& w, const std::vector<SegmentInfo>& segments, OutputStaging& staging);

/// The part of `grid` (same spacing and direction) that holds `mesh`'s nodes, `pad` voxels
/// wider on every side, clamped to `grid`.
ImageGeometry meshBoxGrid(const TetMesh& mesh, const ImageGeometry& grid, int pad);

/// Computes the modelling field of `mesh` displaced by `u` on the mesh's box of `preopGrid`
/// (meshBoxGrid, 2 voxels of d = 0 around the brain; meshModelingField: exact, for points,
/// models and tracts) and writes it to `h5` and `nrrd` (output_names::modelingH5 and
/// modelingNrrd in a staging directory).
void writeModelingField(const TetMesh& mesh, const Eigen::Matrix3Xd& u, const ImageGeometry& preopGrid,
                        const std::filesystem::path& h5, const std::filesystem::path& nrrd);

/// Inputs of `brainshift warp`.
struct WarpJobInputs {
  std::filesystem::path mesh;    ///< .vtu with point data "displacement" (register's mesh_preop.vtu)
  std::filesystem::path image;   ///< preop image to warp
  std::filesystem::path labels;  ///< preop labelmap to warp (optional)
  std::filesystem::path grid;    ///< image whose grid the outputs use (optional: the image's own)
  Interpolation interpolation = Interpolation::Linear;  ///< image resampling
  std::string labelTable;        ///< names of the warped segmentation's segments (labelNames: a built-in table or colour table file; empty: a .seg.nrrd's own names, else "brainshift")
};

/// Runs the warp stage from files into `outDir` (staged, then moved into place). Returns the
/// files written. Throws InputError naming the file (no displacement array, wrong size, ...).
std::vector<std::filesystem::path> runWarpJob(const WarpJobInputs& inputs, const std::filesystem::path& outDir);

}  // namespace brainshift
