#include "report/structure_report.h"

#include <future>
#include <map>

#include "core/error.h"
#include "report/label_overlap.h"
#include "report/label_statistics.h"

namespace brainshift {

std::vector<StructureReport> structureReports(const LabelImage& preop, const LabelImage& predicted,
                                              const LabelImage* intraop, const std::vector<StructureSpec>& specs) {
  const char* kPreop = "preop labelmap";
  const char* kPredicted = "warped preop labelmap";
  const char* kIntraop = "intraop labelmap";
  const auto preStats = labelStatistics(preop);
  const auto predStats = labelStatistics(predicted);
  std::map<Label, LabelStatistics> obsStats;
  if (intraop) obsStats = labelStatistics(*intraop);
  const auto get = [](const std::map<Label, LabelStatistics>& m, const StructureSpec& s, const char* source) {
    const auto it = m.find(s.label);
    if (it == m.end())
      throw InputError(std::string(source) + ": label " + std::to_string(s.label) + " (" + s.name +
                       ") has no voxel");
    return it->second;
  };
  // The overlaps (distance maps: most of the cost) run concurrently; their results, and any
  // error, are taken in spec order below, so the first failing structure is the one reported.
  std::vector<std::future<LabelOverlap>> overlaps;
  if (intraop)
    for (const auto& spec : specs)
      overlaps.push_back(std::async(std::launch::async, [&predicted, intraop, label = spec.label, kPredicted, kIntraop] {
        return labelOverlap(predicted, *intraop, label, kPredicted, kIntraop, false);
      }));
  std::vector<StructureReport> rows;
  for (std::size_t n = 0; n < specs.size(); ++n) {
    const StructureSpec& spec = specs[n];
    StructureReport r;
    r.name = spec.name;
    r.label = spec.label;
    const auto pre = get(preStats, spec, kPreop);
    const auto pred = get(predStats, spec, kPredicted);
    r.preopVolumeMm3 = pre.volumeMm3;
    r.preopCog = pre.centroid;
    r.predictedCog = pred.centroid;
    r.predictedShift = pred.centroid - pre.centroid;
    if (intraop) {
      const auto obs = get(obsStats, spec, kIntraop);
      r.observedCog = obs.centroid;
      r.observedShift = obs.centroid - pre.centroid;
      r.shiftError = r.predictedShift - *r.observedShift;
      const auto o = overlaps[n].get();
      r.dice = o.dice;
      r.hausdorff95Mm = o.hausdorff95Mm;
      r.hausdorffMaxMm = o.hausdorffMaxMm;
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace brainshift
