#pragma once
// Labelled image → labelled tetrahedral mesh (CGAL Mesh_3, one subdomain per label).
#include <map>
#include <string>
#include <vector>

#include "core/image_grid.h"
#include "core/tet_mesh.h"

namespace brainshift {

/// A ball meshed finer than its labels' size (local refinement, e.g. around a craniotomy).
struct RefinementBall {
  Eigen::Vector3d centreMm = Eigen::Vector3d::Zero();  ///< LPS centre, mm
  double radiusMm = 0;                                 ///< radius, mm
  double sizeMm = 0;                                   ///< cell and facet size inside, mm (only ever refines)
};

/// Mesh_3 criteria and optimisation switches. Sizes in mm.
struct ImageMeshOptions {
  double sizeMm = 3.0;                     ///< default cell size: upper bound on tet circumradius, also the facet size, mm
  std::map<Label, double> labelSizeMm;     ///< per-label cell size overriding sizeMm (e.g. {2: 2.0} for ventricles)
  std::vector<RefinementBall> refine;      ///< balls meshed at min(their size, the label's size)
  std::vector<Label> labels;               ///< labels to mesh; others are treated as outside. Empty: every non-zero label
  double facetDistanceMm = 0;              ///< bound on facet-centre distance to the label surface, mm; ≤ 0: auto = 0.15 × smallest size
  double facetAngleDeg = 25.0;             ///< lower bound on surface-triangle angles, degrees (≤ 30 for termination)
  double cellRadiusEdgeRatio = 3.0;        ///< upper bound on circumradius / shortest edge of tets
  double labelSmoothingMm = 0.0;           ///< σ of CGAL's Gaussian label weights (smooth, staircase-free surfaces), mm; 0 = off
  bool perturb = true;                     ///< sliver perturbation after refinement
  bool exude = true;                       ///< sliver exudation after refinement
  bool odt = false;                        ///< ODT smoothing (slower)
  bool lloyd = false;                      ///< Lloyd smoothing (slower)
  /// perturb/exude target (CGAL sliver_bound): smallest dihedral angle they try to reach,
  /// degrees. A target, not a guarantee: where it is out of reach perturbation runs until
  /// it gives up, and the mesh's smallest angle (MeshQuality::minDihedralDeg) stays below it.
  double sliverBoundDeg = 7.0;
  /// Refuse (InputError) when estimateTetCount (tet_count_estimate.h) predicts more tets than
  /// this, before CGAL runs (for hours, out of memory). A whole brain at 1 mm predicts about 1e7;
  /// the default suits 24 GiB of memory (a user with more raises it: names.maxTets).
  double maxPredictedTets = 2e7;
  /// How error messages name the options (the caller's flag or scene key).
  struct Names {
    std::string size = "--size-mm";         ///< sizeMm
    std::string labelSize = "--label-size"; ///< labelSizeMm
    std::string labels = "--labels";        ///< labels
    std::string refine = "refine";          ///< refine
    std::string maxTets = "--max-tets";     ///< maxPredictedTets
  } names;
};

/// Wall time of the meshing phases, seconds.
struct ImageMeshTimings {
  double weights = 0;    ///< Gaussian label weights (smoothLabels)
  double refine = 0;     ///< Delaunay refinement
  double optimise = 0;   ///< ODT/Lloyd/perturb/exude
  double total = 0;      ///< everything, including export
};

/// Meshes the labelled image. Tet labels are the image labels; node positions are LPS mm
/// (image origin, spacing and direction applied); tets positively oriented; facets filled.
/// Throws InputError if a requested label is absent, nothing is left to mesh, or the
/// geometry is unusable (requireUsableGeometry: zero spacing, non-orthonormal direction).
TetMesh meshLabelImage(const LabelImage& labels, const ImageMeshOptions& options,
                       ImageMeshTimings* timings = nullptr);

}  // namespace brainshift
