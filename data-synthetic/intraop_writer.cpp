#include "intraop_writer.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/atomic_write.h"
#include "core/error.h"
#include "image/image_io.h"
#include "image/segmentation_io.h"
#include "mesh/mesh_io.h"
#include "report/markups_io.h"
#include "warp/displacement_field_io.h"

namespace brainshift {
namespace {

nlohmann::json vec(const Eigen::Vector3d& v) { return nlohmann::json::array({v[0], v[1], v[2]}); }

void writeJson(const nlohmann::json& j, const std::filesystem::path& path) {
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw OutputError("cannot write " + path.string());
  });
}

// The exposed cortex as a facet-only mesh, so that mesh_io writes it (.vtp, SPACE = LPS).
void writeSurfaceVtp(const TriangleSurface& s, const std::filesystem::path& path) {
  TetMesh m;
  m.X = s.V;
  m.facets = s.F;
  m.facetLabels = Eigen::Matrix2Xi::Zero(2, s.F.cols());
  m.facetLabels.row(0).setConstant(kParenchyma);
  writeFacetsVtp(m, path);
}

nlohmann::json cogJson(const IntraopCase& c) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& s : c.cogs)
    a.push_back({{"label", s.label}, {"name", labelName(s.label)},
                 {"mesh_volume_preop_mm3", s.preopVolumeMm3}, {"mesh_volume_intraop_mm3", s.intraopVolumeMm3},
                 {"cog_preop_mesh_lps_mm", vec(s.preopMesh)}, {"cog_intraop_mesh_lps_mm", vec(s.intraopMesh)},
                 {"shift_mesh_mm", vec(s.intraopMesh - s.preopMesh)},
                 {"shift_mesh_norm_mm", (s.intraopMesh - s.preopMesh).norm()},
                 {"cog_preop_labelmap_lps_mm", vec(s.preopImage)},
                 {"cog_intraop_labelmap_lps_mm", vec(s.intraopImage)},
                 {"intraop_labelmap_volume_fraction", s.intraopImageFraction}});
  return {{"coordinate_system", "LPS"},
          {"units", "mm"},
          {"description", "centres of gravity per label: *_mesh from the truth mesh (volume-weighted tet "
                          "centroids, exact for the FE map); *_labelmap from the voxels (the intraop labelmap is "
                          "cropped to the intraop field of view: see intraop_labelmap_volume_fraction)"},
          {"structures", a}};
}

nlohmann::json solveJson(const IntraopCase& c) {
  const TruthSolution& t = c.truth;
  const TruthModelOptions& m = c.options.model;
  nlohmann::json phases = nlohmann::json::object();
  for (const auto& p : t.solve.timings) phases[p.name] = p.seconds;
  double maxU = 0, maxCortex = 0;
  for (Eigen::Index v = 0; v < t.mesh.X.cols(); ++v) maxU = std::max(maxU, t.u.col(v).norm());
  for (int v : t.cortexNodes) maxCortex = std::max(maxCortex, t.u.col(v).norm());
  return {{"model", {{"mesh_size_mm", m.meshSizeMm}, {"element", "averaged-nodal-pressure linear tet"},
                     {"material", "Ogden"}, {"alpha", m.alpha},
                     {"E_Pa", {{"parenchyma", m.parenchymaE}, {"brainstem", m.parenchymaE}, {"tumour", m.tumourE},
                               {"ventricles", m.ventricleE}}},
                     {"poisson", {{"parenchyma", m.poisson}, {"brainstem", m.poisson}, {"tumour", m.poisson},
                                  {"ventricles", m.ventriclePoisson}}},
                     {"skull_contact", m.skullContact}, {"brainstem_end_mm", m.brainstemEndMm},
                     {"solver", "adaptive dynamic relaxation"}, {"tolerance_mm", m.toleranceMm}}},
          {"status", toString(t.solve.status)},
          {"converged", t.solve.converged()},
          {"message", t.solve.message},
          {"iterations", t.solve.iterations},
          {"error_estimate_mm", t.solve.errorEstimate},
          {"min_J", t.solve.minJ},
          {"nodes", t.mesh.nodeCount()},
          {"tets", t.mesh.tetCount()},
          {"cortex_nodes", t.cortexNodes.size()},
          {"brainstem_nodes", t.brainstemNodes.size()},
          {"contact_nodes", t.contactNodes.size()},
          {"skull_surface_split_edges", t.skullSplitEdges},
          {"exposed_facets", t.exposedFacets.size()},
          {"max_displacement_mm", maxU},
          {"max_cortex_displacement_mm", maxCortex},
          {"warp_inverted_tets", c.warpInvertedTets},
          {"solver_phases_s", phases},
          {"stages_s", {{"mesh", c.timings.mesh}, {"solve", c.timings.solve}, {"warp", c.timings.warp},
                        {"images", c.timings.images}, {"total", c.timings.total}}}};
}

nlohmann::json intraopSection(const IntraopCase& c) {
  const IntraopOptions& o = c.options;
  const auto& g = c.t1.geometry;
  return {{"preset", o.preset},
          {"seed", o.seed},
          {"craniotomy", {{"centre_lps_mm", vec(c.truth.centre)}, {"axis_lps", vec(c.truth.axis)},
                          {"radius_mm", o.craniotomy.radiusMm}, {"depth_mm", o.craniotomy.depthMm},
                          {"profile", "u = -depth cos^2(pi rho / (2 radius)) axis on cortex nodes with rho < radius"}}},
          {"rigid_motion", {{"rotation_deg", vec(o.rigid.rotationDeg)}, {"translation_mm", vec(o.rigid.translationMm)},
                            {"about_lps_mm", vec(kPhantomBrainCentre)},
                            {"note", "imposed on the brainstem's lower end and added to the cortex load; "
                                     "registration assumes it is 0"}}},
          {"imaging", {{"slice_axis", o.imaging.sliceAxis}, {"slice_spacing_mm", o.imaging.sliceSpacingMm},
                       {"fov_mm", vec(o.imaging.fovMm)}, {"noise_sigma", o.imaging.noiseSigma},
                       {"size", g.size}, {"origin", vec(g.origin)}, {"spacing", vec(g.spacing)}}},
          {"evidence", {{"t1", "intraop_t1.nrrd"}, {"labels", "intraop_labels.nrrd"},
                        {"segmentation", "intraop_labels.seg.nrrd"}, {"exposed_cortex", "exposed_cortex.vtp"}}},
          {"truth", {{"displacement_field", "truth/displacement_field.nrrd"},
                     {"displacement_field_h5", "truth/displacement_field.h5"}, {"cog", "truth/cog.json"},
                     {"preop_landmarks", "truth/preop_landmarks.mrk.json"},
                     {"intraop_landmarks", "truth/intraop_landmarks.mrk.json"},
                     {"mesh", "truth/truth_mesh.vtu"}, {"solve", "truth/truth_solve.json"}}}};
}

}  // namespace

void writeIntraopCase(const IntraopCase& c, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir / "truth", ec);
  if (ec) throw OutputError("cannot create case directory " + (dir / "truth").string() + ": " + ec.message());
  writeScalarImage(c.t1, dir / "intraop_t1.nrrd");
  writeLabelImage(c.labels, dir / "intraop_labels.nrrd");
  std::vector<SegmentInfo> segments;
  for (Label l : {kParenchyma, kVentricles, kTumour, kBrainstem, kCsf, kSkull})
    segments.push_back({l, labelName(l), labelColor(l)});
  writeSegmentation(c.labels, segments, dir / "intraop_labels.seg.nrrd");
  writeSurfaceVtp(c.exposedCortex, dir / "exposed_cortex.vtp");

  const auto truth = dir / "truth";
  writeDisplacementFieldNrrd(c.field, truth / "displacement_field.nrrd");
  writeDisplacementFieldH5(c.field, truth / "displacement_field.h5");
  writeJson(cogJson(c), truth / "cog.json");
  PointList pre{"preop landmarks", {}}, intra{"intraop landmarks", {}};
  for (const auto& l : c.landmarks) {
    pre.points.push_back({l.label, l.preop, labelName(l.structure)});
    intra.points.push_back({l.label, l.intraop, labelName(l.structure)});
  }
  writeMarkupsJson(pre, truth / "preop_landmarks.mrk.json");
  writeMarkupsJson(intra, truth / "intraop_landmarks.mrk.json");
  MeshFields fields;
  fields.point.push_back({"displacement", c.truth.u.leftCols(c.truth.mesh.nodeCount())});
  writeMeshVtu(c.truth.mesh, truth / "truth_mesh.vtu", fields);
  writeJson(solveJson(c), truth / "truth_solve.json");

  // case.json: keep the preop half's content, add/replace the intraop section.
  nlohmann::json cj = nlohmann::json::object();
  const auto casePath = dir / "case.json";
  if (std::filesystem::exists(casePath)) {
    std::ifstream in(casePath);
    try {
      in >> cj;
    } catch (const nlohmann::json::exception& e) {
      throw InputError(casePath.string() + ": not valid JSON: " + e.what());
    }
  }
  cj["intraop"] = intraopSection(c);
  writeJson(cj, casePath);
}

}  // namespace brainshift
