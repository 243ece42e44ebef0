#pragma once
// The registration report as plain data; report_tables.h writes it, structure_report.h
// and landmark_error.h fill its rows. Vectors are LPS mm; RAS = (−x, −y, z).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/image_grid.h"
#include "report/landmark_error.h"

namespace brainshift {

/// One segmented structure (tumour, ventricles, every meshed label).
struct StructureReport {
  std::string name;                                          ///< structure name, e.g. "tumour"
  Label label = 0;                                           ///< label value in the labelmaps
  double preopVolumeMm3 = 0;                                 ///< preop volume, mm³
  Eigen::Vector3d preopCog = Eigen::Vector3d::Zero();        ///< preop centre of gravity, LPS mm
  Eigen::Vector3d predictedCog = Eigen::Vector3d::Zero();    ///< COG of the warped preop label, LPS mm
  Eigen::Vector3d predictedShift = Eigen::Vector3d::Zero();  ///< predictedCog − preopCog, LPS mm
  std::optional<Eigen::Vector3d> observedCog;                ///< COG in the intraop labelmap, LPS mm
  std::optional<Eigen::Vector3d> observedShift;              ///< observedCog − preopCog, LPS mm
  std::optional<Eigen::Vector3d> shiftError;                 ///< predictedShift − observedShift, LPS mm
  std::optional<double> dice;                                ///< Dice of warped preop vs intraop label
  std::optional<double> hausdorff95Mm;                       ///< 95 % Hausdorff distance, mm
  std::optional<double> hausdorffMaxMm;                      ///< maximum Hausdorff distance, mm
};

/// Wall time of one stage.
struct StageTime {
  std::string name;    ///< stage, e.g. "mesh", "solve", "warp"
  double seconds = 0;  ///< wall time, s
};

/// Everything the report states.
struct RegistrationReport {
  std::string caseName;                       ///< title of the report
  std::vector<StructureReport> structures;    ///< one row per structure
  std::vector<LandmarkError> landmarks;       ///< landmark pairs (empty when none were given)
  double maxDisplacementMm = 0;               ///< max nodal |u|, mm
  double meanDisplacementMm = 0;              ///< mean nodal |u|, mm
  double minJacobian = 1;                     ///< min element J = det F
  std::string evidence;                       ///< intraop evidence used, e.g. "exposed-surface model cortex.vtp"
  std::size_t drivenNodes = 0;                ///< mesh nodes the evidence drove
  std::string modelled;                       ///< what the model included (materials, contact, loads)
  std::vector<std::string> notes;             ///< caveats for the reader (e.g. a structure cut by the field of view)
  std::vector<StageTime> timings;             ///< wall time of every stage, in order
  std::vector<std::string> figures;           ///< figure files (relative to the report) to show
};

/// LPS → RAS for points and vectors: negate x and y.
inline Eigen::Vector3d lpsToRas(const Eigen::Vector3d& v) { return {-v.x(), -v.y(), v.z()}; }

}  // namespace brainshift
