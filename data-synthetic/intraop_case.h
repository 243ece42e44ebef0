#pragma once
// The intraoperative half of a synthetic case, generated from its preop phantom by the
// truth model (intraop_truth.h): the degraded intraop T1, the intraop labelmap, the
// exposed-cortex surface, and the ground truth (true resampling field, structure centres
// of gravity, landmark pairs). Registration sees only the evidence, never the truth.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/image_grid.h"
#include "intraop_options.h"
#include "intraop_truth.h"
#include "mesh/surface_io.h"
#include "phantom.h"

namespace brainshift {

/// A landmark pair: a point inside the brain and where the truth model moved it.
struct LandmarkPair {
  std::string label;                                   ///< "L1", "L2", ... (pairs match on it)
  Label structure = kParenchyma;                       ///< label of the tet it lies in
  Eigen::Vector3d preop = Eigen::Vector3d::Zero();     ///< preop position X, LPS mm
  Eigen::Vector3d intraop = Eigen::Vector3d::Zero();   ///< intraop position X + u(X), LPS mm
};

/// Centre of gravity of one structure, before and after the shift.
struct StructureCog {
  Label label = kParenchyma;
  double preopVolumeMm3 = 0;                                ///< truth-mesh volume of the label, preop, mm³
  double intraopVolumeMm3 = 0;                              ///< the same, deformed, mm³
  Eigen::Vector3d preopMesh = Eigen::Vector3d::Zero();      ///< volume-weighted centroid of the label's reference tets, mm
  Eigen::Vector3d intraopMesh = Eigen::Vector3d::Zero();    ///< ... of its deformed tets (exact for the FE map), mm
  Eigen::Vector3d preopImage = Eigen::Vector3d::Zero();     ///< voxel centroid in the preop labelmap, mm
  Eigen::Vector3d intraopImage = Eigen::Vector3d::Zero();   ///< voxel centroid in the intraop labelmap (FOV-cropped), mm
  double intraopImageFraction = 0;                          ///< intraop voxel volume / preop voxel volume (< 1: cut by the FOV)
};

/// Wall time of the stages, s.
struct IntraopTimings {
  double mesh = 0, solve = 0, warp = 0, images = 0, total = 0;
};

struct IntraopCase {
  IntraopOptions options;            ///< as given (validated)
  TruthSolution truth;               ///< truth mesh, displacements, solver report
  ScalarImage t1;                    ///< degraded intraop T1 on the intraop grid
  LabelImage labels;                 ///< intraop labelmap on the intraop grid
  DisplacementImage field;           ///< true resampling field on the intraop grid: x + d(x) = preop point
  TriangleSurface exposedCortex;     ///< deformed exterior cortex facets inside the craniotomy, LPS mm
  std::vector<LandmarkPair> landmarks;  ///< landmark pairs: 2 in the tumour, the rest in parenchyma (half within 45 mm of the craniotomy), ≥ 5 mm inside the brain surface
  std::vector<StructureCog> cogs;    ///< labels 1–4
  int warpInvertedTets = 0;          ///< deformed tets skipped by the warp (J ≤ 0); 0 expected
  IntraopTimings timings;
};

/// Builds the intraop half of `preop` (made by makePhantom(preopOptions)).
/// Images: the field is the exact inverse of the truth mesh map on a fine copy of the
/// intraop grid (sub-slices sliceSpacing/n, n odd); outside the deformed brain it is 0, so
/// skull and CSF stay. Labels and the clean (noise-free) preop T1 are resampled through it,
/// then where tissue left (inside the preop brain mesh, outside the deformed one) the voxel
/// becomes CSF — or air (label 0, T1 0) inside the craniotomy cylinder, where the bone flap
/// and the CSF are gone too. The T1 is averaged over each slice's n sub-slices and given
/// Gaussian noise; labels and field are taken at the slice centres.
/// Throws InputError naming the option on bad options. A non-converged truth solve is
/// reported in truth.solve.status (the caller decides).
IntraopCase makeIntraopCase(const PhantomOptions& preopOptions, const PhantomCase& preop,
                            const IntraopOptions& options);

/// The intraop grid of a preop grid (intraop_options.h: IntraopImagingOptions).
ImageGeometry intraopGrid(const ImageGeometry& preop, const IntraopImagingOptions& imaging,
                          const Eigen::Vector3d& craniotomyAxis);

}  // namespace brainshift
