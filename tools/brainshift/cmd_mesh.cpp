// `brainshift mesh`: labelmap (CGAL) or closed surface (TetGen) → labelled tet mesh (.vtu).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/image_geometry_check.h"
#include "image/image_io.h"
#include "mesh/image_mesher.h"
#include "mesh/mesh_io.h"
#include "mesh/mesh_quality.h"
#include "mesh/surface_mesher.h"

namespace brainshift::cli {
namespace {

struct MeshArgs {
  std::string labels, surface, out, facetsOut, reportOut, surfaceSpace = "file";
  std::vector<std::string> labelSizes;
  std::vector<int> meshLabels;
  ImageMeshOptions image;
  bool noOptimise = false;
};

nlohmann::json toJson(const MeshQuality& q) {
  nlohmann::json j = {{"nodes", q.nodes}, {"tets", q.tets}, {"facets", q.facets},
                      {"min_dihedral_deg", q.minDihedralDeg}, {"max_dihedral_deg", q.maxDihedralDeg},
                      {"tets_below_5deg", q.below5Deg}, {"tets_below_10deg", q.below10Deg},
                      {"max_radius_edge", q.maxRadiusEdge}, {"mean_radius_edge", q.meanRadiusEdge},
                      {"invalid_tets", q.invalidTets}};
  for (const auto& [l, lv] : q.perLabel)
    j["labels"][std::to_string(l)] = {{"tets", lv.tets}, {"mesh_mm3", lv.meshMm3}, {"voxel_mm3", lv.voxelMm3}};
  return j;
}

void run(const MeshArgs& a) {
  TetMesh mesh;
  LabelImage labels;
  const bool fromImage = !a.labels.empty();
  if (fromImage) {
    labels = readLabelImage(a.labels);
    requireUsableGeometry(labels.geometry, a.labels);
    ImageMeshOptions o = a.image;
    o.labels.assign(a.meshLabels.begin(), a.meshLabels.end());
    o.labelSizeMm = parseLabelSizes(a.labelSizes);
    if (a.noOptimise) o.perturb = o.exude = false;
    std::cerr << "meshing " << a.labels << " (size " << o.sizeMm << " mm)...\n";
    mesh = meshLabelImage(labels, o);
  } else {
    SurfaceMeshOptions o;
    o.sizeMm = a.image.sizeMm;
    o.space = a.surfaceSpace == "LPS" ? SurfaceSpace::LPS
              : a.surfaceSpace == "RAS" ? SurfaceSpace::RAS : SurfaceSpace::FromFile;
    std::cerr << "meshing surface " << a.surface << " with TetGen...\n";
    mesh = meshSurfaceFile(a.surface, o);
  }
  const MeshQuality q = measureQuality(mesh, fromImage ? &labels : nullptr);
  std::cout << formatQuality(q);
  if (q.invalidTets > 0)
    throw NumericalFailure("mesh has " + std::to_string(q.invalidTets) +
                           " inverted or zero-volume tets; nothing written");
  MeshFields fields;
  fields.cell.push_back({"quality", minDihedralPerTet(mesh).transpose()});
  writeMeshVtu(mesh, a.out, fields);
  if (!a.facetsOut.empty()) writeFacetsVtp(mesh, a.facetsOut);
  if (!a.reportOut.empty())
    writeAtomically(a.reportOut, [&](const std::filesystem::path& tmp) {
      std::ofstream(tmp) << toJson(q).dump(2) << "\n";
    });
  std::cout << "wrote " << a.out << "\n";
}

}  // namespace

std::map<Label, double> parseLabelSizes(const std::vector<std::string>& items) {
  std::map<Label, double> out;
  for (const auto& s : items) {
    const auto colon = s.find(':');
    try {
      if (colon == std::string::npos) throw std::invalid_argument(s);
      const int l = std::stoi(s.substr(0, colon));
      const double mm = std::stod(s.substr(colon + 1));
      if (l <= 0 || l > 65535) throw std::invalid_argument(s);
      out[static_cast<Label>(l)] = mm;
    } catch (const std::exception&) {
      throw CLI::ValidationError("--label-size", "expected LABEL:MM (e.g. 2:2.0), got '" + s + "'");
    }
  }
  return out;
}

void addMeshCommand(CLI::App& app) {
  auto a = std::make_shared<MeshArgs>();
  auto* c = app.add_subcommand("mesh", "Labelled tetrahedral mesh from a labelmap (CGAL Mesh_3) or a closed surface (TetGen)");
  auto* src = c->add_option_group("input", "exactly one input");
  src->add_option("--labels", a->labels, "labelmap (.nrrd, .seg.nrrd, .nii.gz, .mha), integer pixels")->check(CLI::ExistingFile);
  src->add_option("--surface", a->surface, "closed surface model (.vtk, .vtp, .stl) for TetGen")->check(CLI::ExistingFile);
  src->require_option(1);
  c->add_option("--out", a->out, "output mesh (.vtu, FieldData SPACE=LPS, cell data label and quality)")->required();
  c->add_option("--size-mm", a->image.sizeMm, "target element size (max circumradius), mm")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--label-size", a->labelSizes, "per-label size LABEL:MM, repeatable (e.g. --label-size 2:2)");
  c->add_option("--max-tets", a->image.maxPredictedTets, "refuse meshing above this predicted tet count (memory, time)")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--mesh-labels", a->meshLabels, "labels to mesh, comma separated (default: every non-zero label)")->delimiter(',');
  c->add_option("--facet-distance-mm", a->image.facetDistanceMm, "max surface approximation distance, mm (default: 0.15 x smallest size)")->check(CLI::PositiveNumber);
  c->add_flag("--no-optimise", a->noOptimise, "skip sliver perturbation and exudation");
  c->add_flag("--odt", a->image.odt, "ODT smoothing (slower)");
  c->add_flag("--lloyd", a->image.lloyd, "Lloyd smoothing (slower)");
  c->add_option("--surface-space", a->surfaceSpace, "coordinates of --surface points: file (tag in file, default LPS), LPS or RAS")
      ->check(CLI::IsMember({"file", "LPS", "RAS"}))->capture_default_str();
  c->add_option("--facets-out", a->facetsOut, "also write boundary/interface facets (.vtp, cell data labels)");
  c->add_option("--report", a->reportOut, "also write the quality report as JSON");
  c->callback([a] { run(*a); });
}

}  // namespace brainshift::cli
