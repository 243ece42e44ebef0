#pragma once
// Target registration error of landmark pairs under a resampling displacement field.
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "core/image_grid.h"
#include "report/markups_io.h"

namespace brainshift {

/// One landmark pair evaluated through the registration.
struct LandmarkError {
  std::string label;                                      ///< landmark label (pairs match on it)
  Eigen::Vector3d preop = Eigen::Vector3d::Zero();        ///< preop position, LPS mm
  Eigen::Vector3d observed = Eigen::Vector3d::Zero();     ///< intraop (observed) position, LPS mm
  Eigen::Vector3d predicted = Eigen::Vector3d::Zero();    ///< model's intraop position φ(preop), LPS mm
  double shiftMm = 0;  ///< |observed − preop|: the error with no registration
  double treMm = 0;    ///< |predicted − observed|
  bool converged = true;  ///< the fixed-point inversion of the field reached 1e-4 mm
};

/// Pairs preop and intraop landmarks — by label when every label is non-empty and unique
/// in both lists, otherwise by order (counts must match) — and maps each preop point
/// through the registration. The field is a resampling field on the intraop grid
/// (x + d(x) is the preop point that moved to x), so φ(p) is the fixed point
/// y = p − d(y), iterated from y = p with trilinear d (itk::VectorLinearInterpolateImageFunction).
/// Throws InputError naming `preopName`/`intraopName` when the lists cannot be paired,
/// or the landmark whose position leaves the field's grid.
std::vector<LandmarkError> landmarkErrors(const PointList& preop, const PointList& intraop,
                                          const DisplacementImage& field, const std::string& preopName,
                                          const std::string& intraopName);

/// Summary of the landmark errors.
struct TreSummary {
  std::size_t count = 0;  ///< landmark pairs
  double meanMm = 0;      ///< mean TRE, mm
  double maxMm = 0;       ///< max TRE, mm
  double meanShiftMm = 0; ///< mean |observed − preop| (the error with no registration), mm
  double maxShiftMm = 0;  ///< max |observed − preop|, mm
};

/// Mean/max of TRE and shift; count 0 when there are no landmarks.
TreSummary treSummary(const std::vector<LandmarkError>& landmarks);

}  // namespace brainshift
