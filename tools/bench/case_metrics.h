#pragma once
// Scores a predicted resampling field against a synthetic case's truth, identically for every
// method (brainshift, elastix, no registration): one function, one result struct.
// The field convention is brainshift's (warp/displacement_field_io.h): the voxel at intraop
// point x holds d(x), x + d(x) being the matching preop point.
#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "core/image_grid.h"
#include "report/landmark_error.h"
#include "report/markups_io.h"

namespace brainshift::bench {

/// A structure to score: label value and name.
struct ScoredStructure {
  Label label = 0;   ///< label value in the labelmaps
  std::string name;  ///< display name
};

/// What to score.
struct MetricsOptions {
  /// Structures with COG, Dice and HD95 rows (tumour, ventricles, parenchyma).
  std::vector<ScoredStructure> structures{{3, "tumour"}, {2, "ventricles"}, {1, "parenchyma"}};
  /// Labels that make up the brain. The field error is taken over intraop voxels whose
  /// truth-warped label AND observed intraop label are one of these: not merely ≠ 0 (CSF 5 and
  /// skull 6 are labelled too), and not where the brain sank away from the skull — there the
  /// truth field is 0 by convention (outside the deformed brain) so the truth-warped label is
  /// still the preop brain's, while the intraop labelmap shows CSF or air.
  std::vector<Label> brainLabels{1, 2, 3, 4};
};

/// A case directory's truth, loaded once (`brainshift phantom --intraop PRESET` layout).
struct CaseTruth {
  std::filesystem::path dir;           ///< case directory
  LabelImage preopLabels;              ///< preop_labels.nrrd
  LabelImage intraopLabels;            ///< intraop_labels.nrrd (observed; on the truth field's grid)
  DisplacementImage trueField;         ///< truth/displacement_field.nrrd, on the intraop grid
  LabelImage truthWarped;              ///< preopLabels resampled (nearest) through trueField
  PointList preopLandmarks;            ///< truth/preop_landmarks.mrk.json
  PointList intraopLandmarks;          ///< truth/intraop_landmarks.mrk.json
};

/// Reads the files above. Throws InputError naming the file (also when the intraop labelmap
/// is not on the truth field's grid).
CaseTruth loadCaseTruth(const std::filesystem::path& caseDir);

/// One structure's scores. COGs are means of voxel centres (report/label_statistics.h), LPS mm.
struct StructureMetrics {
  Label label = 0;                                          ///< label value
  std::string name;                                         ///< structure name
  /// COG(truth-warped) − COG(preop labels resampled unmoved onto the intraop grid): the shift
  /// to recover, seen through the same grid and crop as the errors (= −error of the zero field), mm.
  Eigen::Vector3d trueShift = Eigen::Vector3d::Zero();
  /// COG(preop warped by the predicted field) − COG(preop warped by the true field), both on the
  /// intraop grid, so voxelisation and the field-of-view crop cancel: the method's error alone, mm.
  /// Caveat: where the brain sank away from the skull (the vacated gap under the craniotomy)
  /// the true field is 0 by convention (outside the deformed brain), so the truth-warped
  /// labelmap keeps the preop labels there (parenchyma and, on the default case, 36 tumour
  /// voxels). A method that also leaves d = 0 there (brainshift) matches it; one that maps the
  /// gap to CSF/air (intensity registration) is charged for it. cogErrorVsObserved has no such
  /// bias (the observed labelmap shows air there); deep structures (ventricles) are unaffected.
  Eigen::Vector3d cogErrorVsTruth = Eigen::Vector3d::Zero();
  double cogErrorVsTruthMm = 0;                             ///< |cogErrorVsTruth|, mm
  /// COG(predicted-warped) − COG(observed intraop labelmap), mm. On synthetic cases the observed
  /// labels are sampled at the slice centres of the same grid and crop, so this differs from
  /// cogErrorVsTruth only in the vacated gap (labelled air/CSF here): the physical truth.
  Eigen::Vector3d cogErrorVsObserved = Eigen::Vector3d::Zero();
  double cogErrorVsObservedMm = 0;                          ///< |cogErrorVsObserved|, mm
  double dice = 0;                                          ///< Dice of predicted-warped vs observed intraop label
  double hausdorff95Mm = 0;                                 ///< 95 % Hausdorff distance of the same pair, mm (report/label_overlap.h)
};

/// Every score of one predicted field.
struct CaseMetrics {
  std::string method;                        ///< e.g. "brainshift", "elastix", "none"
  std::vector<StructureMetrics> structures;  ///< in MetricsOptions::structures order
  std::size_t brainVoxels = 0;               ///< intraop voxels in the brain (MetricsOptions::brainLabels)
  std::size_t vacatedVoxels = 0;             ///< truth-warped brain voxels the brain left (observed not brain): excluded
  double fieldErrorMeanMm = 0;               ///< mean |d_pred − d_true| over those voxels, mm
  double fieldErrorP95Mm = 0;                ///< 95th percentile of |d_pred − d_true| over them, mm
  double fieldErrorMaxMm = 0;                ///< max of the same, mm
  double trueDisplacementMeanMm = 0;         ///< mean |d_true| over them (scale of the errors), mm
  TreSummary tre;                            ///< truth landmark pairs mapped through the predicted field
  std::size_t treNotConverged = 0;           ///< landmarks whose field inversion missed 1e-4 mm
};

/// Scores `predicted` (a resampling field on the truth's intraop grid). Throws InputError when
/// its grid differs from the truth field's, or a structure vanishes from a warped labelmap.
CaseMetrics scoreField(const CaseTruth& truth, const DisplacementImage& predicted, const std::string& method,
                       const MetricsOptions& options = {});

/// The structure called `name` in m, or nullptr when m has none.
const StructureMetrics* findStructure(const CaseMetrics& m, const std::string& name);

/// Human-readable block (one line per structure, then field error and TRE).
void printMetrics(std::ostream& out, const CaseMetrics& m);

/// Long-format CSV: `method,structure,metric,value` (structure "brain" for the field and TRE rows).
void writeMetricsCsvHeader(std::ostream& out);
void writeMetricsCsvRows(std::ostream& out, const CaseMetrics& m);

}  // namespace brainshift::bench
