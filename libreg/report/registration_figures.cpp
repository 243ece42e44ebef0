#include "report/registration_figures.h"

#include "report/figures.h"

#include <cctype>
#include <cstdio>
#include <string>

namespace brainshift {

Eigen::Vector3d figureCentre(const std::vector<StructureReport>& structures, Label figureLabel,
                             const ImageGeometry& grid) {
  Eigen::Vector3d centre = grid.indexToPhysical(Eigen::Vector3d(grid.size[0], grid.size[1], grid.size[2]) / 2);
  for (const auto& s : structures)
    if (s.label == figureLabel) centre = s.predictedCog;
  return centre;
}

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// "AXIAL, S 41.0 mm, THROUGH THE PREDICTED TUMOUR COG" (Slicer's RAS slice position).
std::string title(const std::string& what, SectionPlane plane, const Eigen::Vector3d& centre, const std::string& name) {
  char position[64];
  if (plane == SectionPlane::Axial) std::snprintf(position, sizeof position, "AXIAL, S %.1f mm", centre.z());
  else std::snprintf(position, sizeof position, "CORONAL, A %.1f mm", -centre.y());
  return what + position + (name.empty() ? "" : ", THROUGH THE " + upper(name));
}

}  // namespace

void writeRegistrationFigures(const RegistrationFigures& f, const std::array<std::filesystem::path, 3>& files) {
  const Rgb preop{255, 60, 60}, predicted{60, 255, 60}, intraop{80, 160, 255};
  std::vector<ContourLayer> contours;
  for (Label l : f.contourLabels) {
    contours.push_back({f.preopLabels, l, preop});
    contours.push_back({f.predictedLabels, l, predicted});
    if (f.intraopLabels) contours.push_back({f.intraopLabels, l, intraop});
  }
  SectionOptions so;
  so.pixelMm = f.pixelMm;
  so.contourPixels = 2;
  so.annotations.enabled = true;
  so.annotations.scale = 3;
  so.annotations.legend = {{preop, "PREOP"}, {predicted, "PREDICTED"}};
  if (f.intraopLabels) so.annotations.legend.push_back({intraop, "INTRAOP"});
  so.annotations.title = title("", SectionPlane::Axial, f.centre, f.centreName);
  writeSectionFigure(*f.background, contours, f.centre, SectionPlane::Axial, files[0], so);
  so.annotations.title = title("", SectionPlane::Coronal, f.centre, f.centreName);
  writeSectionFigure(*f.background, contours, f.centre, SectionPlane::Coronal, files[1], so);
  so.annotations.title = title("|D| IN mm, ", SectionPlane::Coronal, f.centre, f.centreName);
  writeDisplacementFigure(*f.field, contours, f.centre, SectionPlane::Coronal, files[2], so);
}

}  // namespace brainshift
