#include "phantom_writer.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/atomic_write.h"
#include "core/error.h"
#include "image/image_io.h"
#include "image/labelmap.h"
#include "image/segmentation_io.h"

namespace brainshift {
namespace {

// First point outside the brain labels on the ray from `from` along `dir` (LPS mm).
Eigen::Vector3d cortexPoint(const LabelImage& labels, const Eigen::Vector3d& from, const Eigen::Vector3d& dir) {
  const auto& g = labels.geometry;
  auto isBrain = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3d ijk = g.physicalToIndex(x).array().round();
    for (int a = 0; a < 3; ++a)
      if (ijk[a] < 0 || ijk[a] >= g.size[a]) return false;
    const Label l = labels.data[g.linear(int(ijk[0]), int(ijk[1]), int(ijk[2]))];
    return l == kParenchyma || l == kTumour || l == kVentricles || l == kBrainstem;
  };
  Eigen::Vector3d x = from;
  for (int step = 0; step < 2000 && isBrain(x); ++step) x += 0.25 * dir;
  return x;
}

// The craniotomy scene of the foundation/solver issues, placed over this phantom's tumour.
nlohmann::json craniotomyScene(const PhantomCase& p, const PhantomOptions& o) {
  const Eigen::Vector3d outward = (o.tumourCentre - kPhantomBrainCentre).normalized();
  const Eigen::Vector3d c = cortexPoint(p.labels, o.tumourCentre, outward);
  const Eigen::Vector3d u = -8.0 * outward;
  double zmin = 1e300;  // lowest parenchyma voxel: the base of the brain
  const auto& g = p.labels.geometry;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        if (p.labels.data[g.linear(i, j, k)] == kParenchyma)
          zmin = std::min(zmin, g.indexToPhysical(Eigen::Vector3d(i, j, k)).z());
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v[0], v[1], v[2]}); };
  return {
      {"description", "craniotomy over the tumour: a 60 mm patch of cortex sinks 8 mm along the inward "
                      "normal; exterior nodes of the lowest 18 mm of the brain (base, brainstem) fixed"},
      {"mesh", {{"labelmap", "preop_labels.nrrd"}, {"size_mm", 4}, {"labels", {1, 2, 3, 4}}}},
      {"materials", {{{"labels", {1, 2, 3, 4}}, {"model", "bimodular"}}}},
      {"boundary_conditions",
       {{{"type", "fixed"},
         {"nodes", {{"all_of", {{{"any_of", {{{"surface", {1, 0}}}, {{"surface", {4, 0}}}}}},
                                {{"plane", {{"point", vec({0, 0, zmin + 18.0})}, {"normal", {0, 0, -1}}}}}}}}}},
        {{"type", "displacement"},
         {"displacement_mm", vec(u)},
         {"nodes", {{"all_of", {{{"surface", {1, 0}}}, {{"sphere", {{"centre", vec(c)}, {"radius_mm", 30}}}}}}}}}}},
      {"solver", {{"type", "dynamic-relaxation"}, {"element", "averaged-pressure"}, {"tolerance_mm", 0.01}}},
      {"outputs", {{"result", "result.vtu"}, {"report", "solve.json"}}}};
}

}  // namespace

void writePhantomCase(const PhantomCase& p, const PhantomOptions& o, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError("cannot create case directory " + dir.string() + ": " + ec.message());
  writeScalarImage(p.t1, dir / "preop_t1.nrrd");
  writeLabelImage(p.labels, dir / "preop_labels.nrrd");
  std::vector<SegmentInfo> segments;
  nlohmann::json labels = nlohmann::json::array();
  const auto counts = labelVoxelCounts(p.labels);
  for (const auto& [l, n] : counts) {
    if (l == 0) continue;
    segments.push_back({l, labelName(l), labelColor(l)});
    labels.push_back({{"value", l}, {"name", labelName(l)},
                      {"volume_mm3", n * p.labels.geometry.voxelVolume()}});
  }
  writeSegmentation(p.labels, segments, dir / "preop_labels.seg.nrrd");
  const auto& g = p.labels.geometry;
  nlohmann::json j = {
      {"kind", "brainshift synthetic phantom (preop half)"},
      {"coordinate_system", "LPS"},
      {"units", "mm"},
      {"options", {{"seed", o.seed}, {"spacing_mm", o.spacing},
                   {"tumour_centre_lps_mm", {o.tumourCentre[0], o.tumourCentre[1], o.tumourCentre[2]}},
                   {"tumour_diameter_mm", o.tumourDiameter}, {"tilt_deg", o.tiltDeg}}},
      {"geometry", {{"size", g.size},
                    {"origin", {g.origin[0], g.origin[1], g.origin[2]}},
                    {"spacing", {g.spacing[0], g.spacing[1], g.spacing[2]}},
                    {"direction_row_major", {g.direction(0, 0), g.direction(0, 1), g.direction(0, 2),
                                             g.direction(1, 0), g.direction(1, 1), g.direction(1, 2),
                                             g.direction(2, 0), g.direction(2, 1), g.direction(2, 2)}}}},
      {"labels", labels},
      {"brain_labels", {kParenchyma, kVentricles, kTumour, kBrainstem}},
      {"files", {{"t1", "preop_t1.nrrd"}, {"labels", "preop_labels.nrrd"},
                 {"segmentation", "preop_labels.seg.nrrd"}, {"craniotomy_scene", "craniotomy_scene.json"}}}};
  writeAtomically(dir / "case.json", [&](const std::filesystem::path& tmp) {
    std::ofstream(tmp) << j.dump(2) << "\n";
  });
  const nlohmann::json scene = craniotomyScene(p, o);
  writeAtomically(dir / "craniotomy_scene.json", [&](const std::filesystem::path& tmp) {
    std::ofstream(tmp) << scene.dump(2) << "\n";
  });
}

}  // namespace brainshift
