#include "phantom_writer.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/atomic_write.h"
#include "core/error.h"
#include "image/image_io.h"
#include "image/labelmap.h"
#include "image/segmentation_io.h"

namespace brainshift {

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
                 {"segmentation", "preop_labels.seg.nrrd"}}}};
  writeAtomically(dir / "case.json", [&](const std::filesystem::path& tmp) {
    std::ofstream(tmp) << j.dump(2) << "\n";
  });
}

}  // namespace brainshift
