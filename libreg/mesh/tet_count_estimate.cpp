#include "mesh/tet_count_estimate.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace brainshift {

double regularTetVolume(double edgeMm) { return edgeMm * edgeMm * edgeMm / (6.0 * std::sqrt(2.0)); }

// On a 20 mm two-slab labelmap at 3 mm it predicts 2 514 tets where CGAL makes 1 662
// (TetCountEstimate.OverestimatesCgal prints both).
TetCountEstimate estimateTetCount(const LabelImage& labels, const std::set<Label>& meshed,
                                  const ImageMeshOptions& o) {
  std::vector<std::size_t> count(std::size_t{1} << 16, 0);  // Label is 16-bit: a flat histogram
  for (Label v : labels.data) ++count[v];
  const double voxelMm3 = labels.geometry.voxelVolume();
  TetCountEstimate e;
  auto add = [&e](double tets, double sizeMm, bool ball, Label label) {
    e.tets += tets;
    if (tets > e.largestPartTets) {
      e.largestPartTets = tets;
      e.largestPartSizeMm = sizeMm;
      e.largestPartIsBall = ball;
      e.largestPartLabel = label;
    }
  };
  double meshedMm3 = 0;
  for (Label l : meshed) {
    const double volume = static_cast<double>(count[l]) * voxelMm3;
    meshedMm3 += volume;
    const auto it = o.labelSizeMm.find(l);
    const double size = it != o.labelSizeMm.end() ? it->second : o.sizeMm;
    add(volume / regularTetVolume(size), size, false, l);
  }
  for (const auto& b : o.refine) {
    const double ballMm3 = 4.0 / 3.0 * M_PI * b.radiusMm * b.radiusMm * b.radiusMm;
    add(std::min(ballMm3, meshedMm3) / regularTetVolume(b.sizeMm), b.sizeMm, true, 0);
  }
  return e;
}

}  // namespace brainshift
