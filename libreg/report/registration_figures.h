#pragma once
// The registration's three figures: axial and coronal T1 sections and a coronal section of
// the displacement magnitude, through the figure structure's predicted centre of gravity,
// with the preop (red), predicted (green) and observed intraop (blue) contours.
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/image_grid.h"
#include "report/registration_report.h"

namespace brainshift {

/// What the figures show.
struct RegistrationFigures {
  const ScalarImage* background = nullptr;      ///< grey image of the T1 sections (the intraop T1, else the warped preop T1)
  const DisplacementImage* field = nullptr;     ///< resampling field, mm: its magnitude is the third figure
  const LabelImage* preopLabels = nullptr;      ///< preop labelmap: red contours
  const LabelImage* predictedLabels = nullptr;  ///< preop labels warped: green contours
  const LabelImage* intraopLabels = nullptr;    ///< observed intraop labelmap: blue contours (null: none)
  std::vector<Label> contourLabels;             ///< labels outlined, in drawing order (each in every labelmap)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< LPS point the sections pass through, mm
  std::string centreName;                       ///< what `centre` is, for the titles (e.g. "predicted tumour COG")
  double pixelMm = 0.25;                        ///< in-plane sampling, mm (641 px across the 160 mm view)
};

/// The sections' centre: the predicted centre of gravity of the structure labelled
/// `figureLabel`, else the centre of `grid` (the output grid), LPS mm.
Eigen::Vector3d figureCentre(const std::vector<StructureReport>& structures, Label figureLabel,
                             const ImageGeometry& grid);

/// Writes the axial T1 section, the coronal T1 section and the coronal displacement
/// section, in that order, to `files` (PNG), each titled with its plane and slice position
/// as Slicer shows it (RAS: axial S = LPS z, coronal A = −LPS y), a legend of the contour
/// colours, the patient directions at the edges and a 10 mm scale bar. Throws OutputError
/// naming the file.
void writeRegistrationFigures(const RegistrationFigures& figures, const std::array<std::filesystem::path, 3>& files);

}  // namespace brainshift
