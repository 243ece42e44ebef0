#include "report/field_of_view.h"

#include <cmath>
#include <map>

#include <stdexcept>

namespace brainshift {

std::vector<std::string> restrictToFieldOfView(std::vector<StructureReport>& structures,
                                               const LabelImage& warpedLabels, const DisplacementImage& field,
                                               const TetMesh& deformed) {
  const ImageGeometry& g = warpedLabels.geometry;
  if (field.data.size() != warpedLabels.data.size())
    throw std::invalid_argument("restrictToFieldOfView: the field and the warped labels must share one grid");
  std::map<Label, double> visible, deformedVolume;
  for (Label l : warpedLabels.data) visible[l] += g.voxelVolume();
  for (int e = 0; e < deformed.tetCount(); ++e)
    deformedVolume[static_cast<Label>(deformed.labels[e])] += tetVolume(deformed, e);
  std::vector<std::string> notes;
  for (auto& st : structures) {
    const double v = deformedVolume[st.label];
    const double fraction = v > 0 ? visible[st.label] / v : 1.0;
    if (fraction >= 0.98) continue;
    notes.push_back(st.name + ": only " + std::to_string(static_cast<int>(std::lround(100 * fraction))) +
                    " % of it lies in the output field of view; its centres of gravity are those of that part");
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t n = 0;
    for (int k = 0; k < g.size[2]; ++k)
      for (int j = 0; j < g.size[1]; ++j)
        for (int i = 0; i < g.size[0]; ++i) {
          const std::size_t at = g.linear(i, j, k);
          if (warpedLabels.data[at] != st.label) continue;
          sum += g.indexToPhysical(Eigen::Vector3d(i, j, k)) + field.data[at].cast<double>();
          ++n;
        }
    if (n == 0) continue;  // nothing in view: the whole structure's COG stays
    st.preopCog = sum / static_cast<double>(n);
    st.predictedShift = st.predictedCog - st.preopCog;
    if (st.observedCog) {
      st.observedShift = *st.observedCog - st.preopCog;
      st.shiftError = st.predictedShift - *st.observedShift;
    }
  }
  return notes;
}

}  // namespace brainshift
