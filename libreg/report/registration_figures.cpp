#include "report/registration_figures.h"

#include "report/figures.h"

namespace brainshift {

Eigen::Vector3d figureCentre(const std::vector<StructureReport>& structures, Label figureLabel,
                             const ImageGeometry& grid) {
  Eigen::Vector3d centre = grid.indexToPhysical(Eigen::Vector3d(grid.size[0], grid.size[1], grid.size[2]) / 2);
  for (const auto& s : structures)
    if (s.label == figureLabel) centre = s.predictedCog;
  return centre;
}

void writeRegistrationFigures(const RegistrationFigures& f, const std::array<std::filesystem::path, 3>& files) {
  std::vector<ContourLayer> contours;
  for (Label l : f.contourLabels) {
    contours.push_back({f.preopLabels, l, {255, 60, 60}});       // preop: red
    contours.push_back({f.predictedLabels, l, {60, 255, 60}});   // predicted: green
    if (f.intraopLabels) contours.push_back({f.intraopLabels, l, {80, 160, 255}});  // intraop: blue
  }
  SectionOptions so;
  so.pixelMm = f.pixelMm;
  writeSectionFigure(*f.background, contours, f.centre, SectionPlane::Axial, files[0], so);
  writeSectionFigure(*f.background, contours, f.centre, SectionPlane::Coronal, files[1], so);
  writeDisplacementFigure(*f.field, contours, f.centre, SectionPlane::Coronal, files[2], so);
}

}  // namespace brainshift
