#include "report/field_of_view.h"

#include <cmath>
#include <map>

namespace brainshift {

std::vector<std::string> fieldOfViewNotes(const std::vector<StructureReport>& structures,
                                          const LabelImage& warpedLabels, const TetMesh& deformed) {
  std::map<Label, double> visible, deformedVolume;
  for (Label l : warpedLabels.data) visible[l] += warpedLabels.geometry.voxelVolume();
  for (int e = 0; e < deformed.tetCount(); ++e)
    deformedVolume[static_cast<Label>(deformed.labels[e])] += tetVolume(deformed, e);
  std::vector<std::string> notes;
  for (const auto& st : structures) {
    const double v = deformedVolume[st.label];
    const double fraction = v > 0 ? visible[st.label] / v : 1.0;
    if (fraction < 0.98)
      notes.push_back(st.name + ": only " + std::to_string(static_cast<int>(std::lround(100 * fraction))) +
                      " % of it lies in the output field of view; its centres of gravity are those of that part");
  }
  return notes;
}

}  // namespace brainshift
