#include "case_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "core/error.h"
#include "image/image_io.h"
#include "report/label_overlap.h"
#include "report/label_statistics.h"
#include "warp/displacement_field_io.h"
#include "warp/resample.h"

namespace brainshift::bench {

CaseTruth loadCaseTruth(const std::filesystem::path& caseDir) {
  CaseTruth t;
  t.dir = caseDir;
  t.preopLabels = readLabelImage(caseDir / "preop_labels.nrrd");
  t.intraopLabels = readLabelImage(caseDir / "intraop_labels.nrrd");
  t.trueField = readDisplacementField(caseDir / "truth" / "displacement_field.nrrd");
  if (!sameGrid(t.intraopLabels.geometry, t.trueField.geometry))
    throw InputError((caseDir / "intraop_labels.nrrd").string() + ": not on the grid of truth/displacement_field.nrrd");
  t.truthWarped = resampleLabels(t.preopLabels, t.trueField);
  t.preopLandmarks = readPointList(caseDir / "truth" / "preop_landmarks.mrk.json");
  t.intraopLandmarks = readPointList(caseDir / "truth" / "intraop_landmarks.mrk.json");
  return t;
}

CaseMetrics scoreField(const CaseTruth& truth, const DisplacementImage& predicted, const std::string& method,
                       const MetricsOptions& options) {
  if (!sameGrid(predicted.geometry, truth.trueField.geometry) ||
      predicted.data.size() != truth.trueField.data.size())
    throw InputError(method + " field: its grid differs from the truth field's (" +
                     (truth.dir / "truth" / "displacement_field.nrrd").string() + "); resample it onto the intraop grid");
  CaseMetrics m;
  m.method = method;

  // Per structure: the same nearest-neighbour warp for the prediction as for the truth.
  const LabelImage predWarped = resampleLabels(truth.preopLabels, predicted);
  DisplacementImage zero;  // the preop labels on the intraop grid, unmoved: the reference of trueShift
  zero.geometry = predicted.geometry;
  zero.data.assign(zero.geometry.voxelCount(), Eigen::Vector3f::Zero());
  const LabelImage unmoved = resampleLabels(truth.preopLabels, zero);
  const std::string predName = method + "-warped preop labelmap";
  for (const ScoredStructure& s : options.structures) {
    StructureMetrics r;
    r.label = s.label;
    r.name = s.name;
    const Eigen::Vector3d pre = labelStatistics(unmoved, s.label, "preop labelmap on the intraop grid").centroid;
    const Eigen::Vector3d tru = labelStatistics(truth.truthWarped, s.label, "truth-warped preop labelmap").centroid;
    const Eigen::Vector3d obs = labelStatistics(truth.intraopLabels, s.label, "intraop labelmap").centroid;
    const Eigen::Vector3d prd = labelStatistics(predWarped, s.label, predName).centroid;
    r.trueShift = tru - pre;
    r.cogErrorVsTruth = prd - tru;
    r.cogErrorVsTruthMm = r.cogErrorVsTruth.norm();
    r.cogErrorVsObserved = prd - obs;
    r.cogErrorVsObservedMm = r.cogErrorVsObserved.norm();
    const LabelOverlap o = labelOverlap(predWarped, truth.intraopLabels, s.label, predName, "intraop labelmap");
    r.dice = o.dice;
    r.hausdorff95Mm = o.hausdorff95Mm;
    m.structures.push_back(r);
  }

  // Dense field error inside the brain, where both the truth-warped and the observed labels say brain.
  const std::set<Label> brain(options.brainLabels.begin(), options.brainLabels.end());
  std::vector<float> err;
  err.reserve(truth.trueField.data.size() / 2);
  double sumErr = 0, sumTrue = 0;
  for (std::size_t v = 0; v < truth.trueField.data.size(); ++v) {
    if (!brain.count(truth.truthWarped.data[v])) continue;
    if (!brain.count(truth.intraopLabels.data[v])) {
      ++m.vacatedVoxels;
      continue;
    }
    const float e = (predicted.data[v] - truth.trueField.data[v]).norm();
    err.push_back(e);
    sumErr += e;
    sumTrue += truth.trueField.data[v].norm();
  }
  m.brainVoxels = err.size();
  if (!err.empty()) {
    m.fieldErrorMeanMm = sumErr / static_cast<double>(err.size());
    m.trueDisplacementMeanMm = sumTrue / static_cast<double>(err.size());
    m.fieldErrorMaxMm = *std::max_element(err.begin(), err.end());
    // Nearest-rank 95th percentile: the smallest e with at least 95 % of the voxels ≤ e.
    const std::size_t k = std::min(err.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * err.size())) - 1);
    std::nth_element(err.begin(), err.begin() + static_cast<std::ptrdiff_t>(k), err.end());
    m.fieldErrorP95Mm = err[k];
  }

  // Landmarks never seen by any method.
  const std::vector<LandmarkError> lm =
      landmarkErrors(truth.preopLandmarks, truth.intraopLandmarks, predicted, "truth/preop_landmarks.mrk.json",
                     "truth/intraop_landmarks.mrk.json");
  m.tre = treSummary(lm);
  m.treNotConverged = static_cast<std::size_t>(std::count_if(lm.begin(), lm.end(), [](const LandmarkError& e) { return !e.converged; }));
  return m;
}

const StructureMetrics* findStructure(const CaseMetrics& m, const std::string& name) {
  for (const StructureMetrics& s : m.structures)
    if (s.name == name) return &s;
  return nullptr;
}

void printMetrics(std::ostream& out, const CaseMetrics& m) {
  char b[256];
  out << "[" << m.method << "]\n";
  std::snprintf(b, sizeof b, "  %-11s %-22s %7s %-22s %7s %6s %7s\n", "structure", "COG err vs truth (x,y,z)", "|.|",
                "COG err vs observed", "|.|", "Dice", "HD95");
  out << b;
  for (const StructureMetrics& s : m.structures) {
    std::snprintf(b, sizeof b, "  %-11s %6.2f %6.2f %6.2f    %7.2f %6.2f %6.2f %6.2f    %7.2f %6.3f %7.2f\n",
                  s.name.c_str(), s.cogErrorVsTruth.x(), s.cogErrorVsTruth.y(), s.cogErrorVsTruth.z(),
                  s.cogErrorVsTruthMm, s.cogErrorVsObserved.x(), s.cogErrorVsObserved.y(), s.cogErrorVsObserved.z(),
                  s.cogErrorVsObservedMm, s.dice, s.hausdorff95Mm);
    out << b;
  }
  std::snprintf(b, sizeof b,
                "  |d_pred - d_true| in the brain (%zu voxels, %zu vacated left out): mean %.3f, p95 %.3f, max %.3f mm "
                "(mean |d_true| %.3f mm)\n",
                m.brainVoxels, m.vacatedVoxels, m.fieldErrorMeanMm, m.fieldErrorP95Mm, m.fieldErrorMaxMm, m.trueDisplacementMeanMm);
  out << b;
  std::snprintf(b, sizeof b, "  TRE over %zu truth landmarks: mean %.3f, max %.3f mm (no registration %.3f / %.3f)%s\n",
                m.tre.count, m.tre.meanMm, m.tre.maxMm, m.tre.meanShiftMm, m.tre.maxShiftMm,
                m.treNotConverged ? " [some inversions did not converge]" : "");
  out << b;
}

void writeMetricsCsvHeader(std::ostream& out) { out << "method,structure,metric,value\n"; }

void writeMetricsCsvRows(std::ostream& out, const CaseMetrics& m) {
  char b[64];
  auto row = [&](const std::string& structure, const char* metric, double v) {
    std::snprintf(b, sizeof b, "%.6g", v);
    out << m.method << ',' << structure << ',' << metric << ',' << b << '\n';
  };
  for (const StructureMetrics& s : m.structures) {
    row(s.name, "true_shift_x_mm", s.trueShift.x());
    row(s.name, "true_shift_y_mm", s.trueShift.y());
    row(s.name, "true_shift_z_mm", s.trueShift.z());
    row(s.name, "cog_error_vs_truth_x_mm", s.cogErrorVsTruth.x());
    row(s.name, "cog_error_vs_truth_y_mm", s.cogErrorVsTruth.y());
    row(s.name, "cog_error_vs_truth_z_mm", s.cogErrorVsTruth.z());
    row(s.name, "cog_error_vs_truth_mm", s.cogErrorVsTruthMm);
    row(s.name, "cog_error_vs_observed_x_mm", s.cogErrorVsObserved.x());
    row(s.name, "cog_error_vs_observed_y_mm", s.cogErrorVsObserved.y());
    row(s.name, "cog_error_vs_observed_z_mm", s.cogErrorVsObserved.z());
    row(s.name, "cog_error_vs_observed_mm", s.cogErrorVsObservedMm);
    row(s.name, "dice", s.dice);
    row(s.name, "hd95_mm", s.hausdorff95Mm);
  }
  row("brain", "voxels", static_cast<double>(m.brainVoxels));
  row("brain", "vacated_voxels", static_cast<double>(m.vacatedVoxels));
  row("brain", "field_error_mean_mm", m.fieldErrorMeanMm);
  row("brain", "field_error_p95_mm", m.fieldErrorP95Mm);
  row("brain", "field_error_max_mm", m.fieldErrorMaxMm);
  row("brain", "true_displacement_mean_mm", m.trueDisplacementMeanMm);
  row("brain", "tre_count", static_cast<double>(m.tre.count));
  row("brain", "tre_mean_mm", m.tre.meanMm);
  row("brain", "tre_max_mm", m.tre.maxMm);
  row("brain", "tre_not_converged", static_cast<double>(m.treNotConverged));
}

}  // namespace brainshift::bench
