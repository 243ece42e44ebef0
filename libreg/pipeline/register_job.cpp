#include "pipeline/register_job.h"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/node_selection.h"
#include "fem/boundary_conditions.h"
#include "fem/dynamic_relaxation.h"
#include "fem/fe_model.h"
#include "fem/newton_solver.h"
#include "fem/smoothed_surface.h"
#include "image/image_io.h"
#include "image/labelmap.h"
#include "image/segmentation_io.h"
#include "mesh/image_mesher.h"
#include "mesh/mesh_io.h"
#include "mesh/surface_io.h"
#include "mesh/rigid_surface_aabb.h"
#include "pipeline/output_staging.h"
#include "pipeline/register_summary.h"
#include "pipeline/void_mapping.h"
#include "pipeline/warp_job.h"
#include "report/figures.h"
#include "report/landmark_error.h"
#include "report/markups_io.h"
#include "report/report_tables.h"
#include "report/structure_report.h"
#include "warp/displacement_field_io.h"
#include "warp/mesh_warp.h"

namespace brainshift {

namespace fs = std::filesystem;

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Exterior nodes of `label` (or of the whole mesh when it has none) within `heightMm`
// above their lowest point (LPS z is superior).
std::vector<int> inferiorEndNodes(const TetMesh& mesh, Label label, double heightMm) {
  NodeSet candidates = nodesOnInterface(mesh, label, 0);
  if (candidates.empty()) candidates = exteriorNodes(mesh);
  double zMin = INFINITY;
  for (int n : candidates) zMin = std::min(zMin, mesh.X(2, n));
  std::vector<int> out;
  for (int n : candidates)
    if (mesh.X(2, n) <= zMin + heightMm) out.push_back(n);
  return out;
}

void writeJson(const nlohmann::json& j, const fs::path& path) {
  writeAtomically(path, [&](const fs::path& tmp) {
    std::ofstream f(tmp);
    f << j.dump(2) << "\n";
    if (!f) throw OutputError(path.string() + ": write failed");
  });
}

// The smallest ball holding the evidence's preop-side points (surface vertices, or preop
// landmarks), grown by `marginMm`; nothing when the evidence has no points (node files).
std::optional<RefinementBall> evidenceBall(const IntraopEvidence& ev, double marginMm, double sizeMm) {
  std::vector<Eigen::Vector3d> pts;
  if (!ev.surface.empty()) {
    const TriangleSurface s = readSurface(ev.surface);
    for (Eigen::Index i = 0; i < s.V.cols(); ++i) pts.push_back(s.V.col(i));
  } else if (!ev.preopLandmarks.empty()) {
    for (const auto& p : readPointList(ev.preopLandmarks).points) pts.push_back(p.lps);
  }
  if (pts.empty()) return std::nullopt;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  double r = 0;
  for (const auto& p : pts) r = std::max(r, (p - c).norm());
  return RefinementBall{c, r + marginMm, sizeMm};
}

}  // namespace

Material labelMaterial(const RegistrationOptions& o, Label l) {
  if (const auto it = o.materials.find(l); it != o.materials.end()) return it->second;
  const auto k = o.relativeStiffness.find(l);
  return k == o.relativeStiffness.end() ? o.parenchyma : scaledStiffness(o.parenchyma, k->second);
}

RegistrationOutcome runRegistration(const RegistrationInputs& in, const RegistrationOptions& opt, const fs::path& outDir) {
  RegistrationOutcome outcome;
  RegistrationReport& rep = outcome.report;
  auto stage = [&](const char* name, Clock::time_point t0) {
    rep.timings.push_back({name, since(t0)});
    if (opt.progress) opt.progress(name, 1.0);
    if (opt.verbose) std::fprintf(stderr, "[register] %-8s %7.2f s\n", name, rep.timings.back().seconds);
  };
  auto begin = [&](const char* name) {
    if (opt.progress) opt.progress(name, 0.0);
    return Clock::now();
  };
  auto say = [&](const std::string& s) {
    if (opt.verbose) std::fprintf(stderr, "[register] %s\n", s.c_str());
  };
  if (in.preopImage.empty()) throw InputError("--preop: the preop image is required");
  if (in.preopLabels.empty()) throw InputError("--labels: the preop labelmap is required");
  // Three attempts at Newton against the faceted outline stalled or cycled (docs/benchmarks.md):
  // refuse at once instead of load-stepping for many minutes without converging.
  if (opt.solver == RegistrationSolver::Newton && opt.skullContact && opt.skullSurface == SkullSurface::Faceted)
    throw InputError("--solver newton (scene model.solver) needs --skull-surface smoothed (scene model.skull_surface: "
                     "\"smoothed\") or --no-contact (scene model.skull_contact: false): Newton does not converge with the "
                     "skull contact on the faceted preop brain outline");
  if (!(opt.skullSpacingMm > 0)) throw InputError("--skull-spacing-mm (scene model.skull_spacing_mm): must be > 0");
  for (const auto& [l, k] : opt.relativeStiffness)
    if (!(k > 0) || !std::isfinite(k))
      throw InputError("relative stiffness of label " + std::to_string(l) +
                       " (--tumour-stiffness, scene model.relative_stiffness): must be positive and finite");

  // --- read ------------------------------------------------------------------------
  auto t = begin("read");
  // The inputs are independent files, mostly zlib inflate: read them concurrently (their
  // errors are reported labelmap first, then the images); the mesh needs only the preop
  // labelmap, so the images are waited for after meshing.
  auto async = [](auto f) { return std::async(std::launch::async, f); };
  const bool haveIntraopLabels = !in.intraopLabels.empty();
  auto preopRead = async([&] { return readScalarImage(in.preopImage); });
  auto labelsRead = async([&] { return readLabelImage(in.preopLabels); });
  auto intraopLabelsRead = async([&] { return haveIntraopLabels ? readLabelImage(in.intraopLabels) : LabelImage{}; });
  // The intraop image gives the output grid and the figures' background (read once, here).
  auto intraopRead = async([&] { return in.intraopImage.empty() ? ScalarImage{} : readScalarImage(in.intraopImage); });
  const LabelImage labels = labelsRead.get();
  requireLabels(labels, opt.meshLabels, in.preopLabels.string());
  const std::set<Label> meshLabelsIn(opt.meshLabels.begin(), opt.meshLabels.end());
  for (Label l : opt.voidLabels)
    if (!meshLabelsIn.count(l))
      throw InputError("void labels: label " + std::to_string(l) + " is not among the meshed labels");
  if (opt.voidLabels.size() >= meshLabelsIn.size()) throw InputError("void labels: every meshed label is a void");
  stage("read", t);

  // --- mesh ------------------------------------------------------------------------
  t = begin("mesh");
  ImageMeshOptions mo;
  mo.sizeMm = opt.meshSizeMm;
  mo.labels = opt.meshLabels;
  mo.labelSizeMm = opt.labelSizeMm;
  mo.refine = opt.refine;
  if (opt.evidenceRefineMm > 0)
    if (const auto ball = evidenceBall(in.evidence, 15.0, opt.evidenceRefineMm)) mo.refine.push_back(*ball);
  const TetMesh mesh = meshLabelImage(labels, mo);
  stage("mesh", t);
  say(std::to_string(mesh.nodeCount()) + " nodes, " + std::to_string(mesh.tetCount()) + " tets");

  // --- loads -----------------------------------------------------------------------
  t = begin("setup");
  // The images were read while CGAL meshed on one core.
  const ScalarImage preop = preopRead.get();
  const LabelImage intraopLabels = intraopLabelsRead.get();
  const ScalarImage intraopT1 = intraopRead.get();
  ImageGeometry grid = preop.geometry;
  if (!in.intraopImage.empty()) grid = intraopT1.geometry;
  else if (haveIntraopLabels) grid = intraopLabels.geometry;
  const EvidenceLoads loads = evidenceLoads(in.evidence, mesh, opt.evidence);
  for (const auto& s : loads.summary) say(s);
  const std::set<int> driven(loads.ids.begin(), loads.ids.end());
  BoundaryConditions bc;
  if (opt.fixedInferiorMm > 0)
    for (int n : inferiorEndNodes(mesh, opt.fixedLabel, opt.fixedInferiorMm))
      if (!driven.count(n)) bc.fixedNodes.push_back(n);
  for (std::size_t k = 0; k < loads.ids.size(); ++k)
    bc.prescribed.push_back({loads.ids[k], loads.u.col(static_cast<Eigen::Index>(k)), {true, true, true}});
  std::vector<std::string> conditions = loads.summary;
  if (opt.fixedInferiorMm > 0)
    conditions.push_back(std::to_string(bc.fixedNodes.size()) + " exterior nodes fixed within " +
                         num(opt.fixedInferiorMm) + " mm of the inferior end of label " + std::to_string(opt.fixedLabel));
  std::unique_ptr<RigidSurface> skull;
  ContactConstraint contact;
  if (opt.skullContact) {
    const TriangleSurface outline = exteriorSurface(mesh);
    skull = makeRigidSurface(outline);
    std::string form = "the preop brain outline";
    if (opt.skullSurface == SkullSurface::Smoothed) {
      SmoothedSurfaceOptions so;
      so.spacing = opt.skullSpacingMm;
      so.threads = opt.threads;
      skull = std::make_unique<SmoothedSurface>(*skull, outline.V.rowwise().minCoeff(), outline.V.rowwise().maxCoeff(), so);
      form = "the preop brain outline smoothed (B-spline of its distance, spacing " + num(so.spacing) +
             " mm), each node at its own level";
    }
    const std::set<int> fixed(bc.fixedNodes.begin(), bc.fixedNodes.end());
    for (int n : exteriorNodes(mesh))
      if (!driven.count(n) && !fixed.count(n)) contact.nodes.push_back(n);
    contact.surface = skull.get();
    conditions.push_back(std::to_string(contact.nodes.size()) + " exterior nodes in frictionless contact with " + form);
  }
  std::set<int> meshLabelSet(mesh.labels.data(), mesh.labels.data() + mesh.labels.size());
  // Voids: the mechanics runs on the solid tets only (node ids mapped both ways).
  const bool voids = !opt.voidLabels.empty();
  const SolidPart part = voids ? solidPart(mesh, opt.voidLabels) : SolidPart{};
  if (voids) {
    const int dropped = mapToSolid(part, bc, contact.nodes);
    if (dropped > 0) conditions.push_back(std::to_string(dropped) + " driven nodes inside a void left undriven");
    std::string v;
    for (Label l : opt.voidLabels) v += (v.empty() ? "" : ", ") + std::to_string(l);
    conditions.push_back("label(s) " + v + " void: " + std::to_string(mesh.nodeCount() - part.solid.nodeCount()) +
                         " inner nodes follow the walls by harmonic extension");
  }
  const TetMesh& feMesh = voids ? part.solid : mesh;
  // A smoothed outline passes near its nodes, not through them: each keeps its rest level.
  if (opt.skullContact && opt.skullSurface == SkullSurface::Smoothed) setRestLevels(contact, feMesh.X);
  std::vector<RegionMaterial> regions;
  for (int l : meshLabelSet) {
    if (opt.voidLabels.count(static_cast<Label>(l))) continue;
    regions.push_back({l, labelMaterial(opt, static_cast<Label>(l)), 1.0e-3});
  }
  FeModelOptions fo;
  fo.formulation = opt.element;
  fo.threads = opt.threads;
  const FeModel model(feMesh, regions, fo);
  stage("setup", t);

  // --- solve -----------------------------------------------------------------------
  t = begin("solve");
  Eigen::Matrix3Xd uFe;
  if (opt.solver == RegistrationSolver::Newton) {
    NewtonOptions no;
    no.contact = contact;
    no.verbose = opt.verbose;
    outcome.solve = solveNewton(model, bc, uFe, no);
  } else {
    DynamicRelaxationOptions dro;
    dro.tolerance = opt.toleranceMm;
    dro.contact = contact;
    dro.verbose = opt.verbose;
    if (opt.progress) dro.progress = [&](double f) { opt.progress("solve", f); };
    outcome.solve = solveDynamicRelaxation(model, bc, uFe, dro);
  }
  // Vertex displacements of the whole mesh (quadratic: midside nodes dropped; voids filled).
  const Eigen::Matrix3Xd u = voids ? fillVoids(mesh, part, uFe) : Eigen::Matrix3Xd(uFe.leftCols(mesh.nodeCount()));
  stage("solve", t);
  say(outcome.solve.message);

  OutputStaging staging(outDir);
  const nlohmann::json sj = solveJson(outcome.solve, loads, conditions, model.nodeCount(), model.elementCount(), opt);
  writeJson(sj, staging.file("solve.json"));
  if (!outcome.solve.converged()) {
    // Only solve.json: nothing of an earlier run may remain beside it looking valid.
    staging.removeStale({"warped_t1.nrrd", "warped_labels.nrrd", "warped_labels.seg.nrrd", "displacement_field.h5",
                         "displacement_field.nrrd", "mesh_preop.vtu", "mesh_intraop.vtu", "report.json", "report.md",
                         "report_structures.tsv", "report_structures.schema.tsv", "report_timings.tsv",
                         "report_timings.schema.tsv", "report_landmarks.tsv", "report_landmarks.schema.tsv",
                         "cog_preop.mrk.json", "cog_predicted.mrk.json", "cog_observed.mrk.json", "figure_axial.png",
                         "figure_coronal.png", "figure_displacement.png"});
    outcome.written = staging.commit();
    return outcome;
  }

  // --- warp ------------------------------------------------------------------------
  t = begin("warp");
  const WarpResult w = warpStage(mesh, u, grid, preop, &labels, opt.interpolation);
  const DisplacementImage& field = w.field;
  const ScalarImage& warped = w.warped;
  const LabelImage& warpedLabels = w.warpedLabels;
  if (w.vacatedVoxels > 0)
    rep.notes.push_back(std::to_string(w.vacatedVoxels) + " voxels the brain vacated (inside the preop mesh, outside the "
                        "deformed one, e.g. under the craniotomy) are label 0 and intensity 0 in the warped T1 and "
                        "labels; the displacement field keeps d = 0 there");
  stage("warp", t);

  // --- report, with the outputs written beside it -----------------------------------
  // The images and fields (zlib, HDF5) and the meshes are written on other threads while
  // the report is computed. Every file is named first: the staging list is touched by one
  // thread at a time (writeWarpOutputs names its own before it starts writing). "write" is
  // the writing left after the report.
  const std::vector<SegmentInfo> segments = segmentInfos(opt.meshLabels, opt.names);
  const fs::path preopVtu = staging.file("mesh_preop.vtu"), intraopVtu = staging.file("mesh_intraop.vtu");
  const std::array<fs::path, 3> figureFiles =
      opt.figures ? std::array<fs::path, 3>{staging.file("figure_axial.png"), staging.file("figure_coronal.png"),
                                            staging.file("figure_displacement.png")}
                  : std::array<fs::path, 3>{};
  TetMesh deformed = mesh;
  deformed.X += u;
  t = begin("report");
  auto warpFiles = std::async(std::launch::async, [&] { writeWarpOutputs(w, segments, staging); });
  auto meshFiles = std::async(std::launch::async, [&] {
    MeshFields mf;
    mf.point.push_back({"displacement", u});
    writeMeshVtu(mesh, preopVtu, mf);
    writeMeshVtu(deformed, intraopVtu, mf);
  });  // on a throw below, ~future waits for both threads
  rep.caseName = "brainshift registration of " + in.preopImage.filename().string();
  std::vector<StructureSpec> specs;
  for (const auto& s : segments) specs.push_back({s.value, s.name});
  rep.structures = structureReports(labels, warpedLabels, haveIntraopLabels ? &intraopLabels : nullptr, specs);
  {
    // A structure partly outside the output grid has the COG of its visible part only:
    // compare its voxels there with its deformed mesh volume (compression is not a crop).
    std::map<Label, double> visible, deformedVolume;
    for (Label l : warpedLabels.data) visible[l] += grid.voxelVolume();
    for (int e = 0; e < deformed.tetCount(); ++e)
      deformedVolume[static_cast<Label>(deformed.labels[e])] += tetVolume(deformed, e);
    for (const auto& st : rep.structures) {
      const double v = deformedVolume[st.label];
      const double fraction = v > 0 ? visible[st.label] / v : 1.0;
      if (fraction < 0.98)
        rep.notes.push_back(st.name + ": only " + std::to_string(static_cast<int>(std::lround(100 * fraction))) +
                            " % of it lies in the output field of view; its centres of gravity are those of that part");
    }
  }
  if (!in.evidence.preopLandmarks.empty())
    rep.landmarks = landmarkErrors(readPointList(in.evidence.preopLandmarks),
                                   readPointList(in.evidence.intraopLandmarks), field,
                                   in.evidence.preopLandmarks.string(), in.evidence.intraopLandmarks.string());
  const Eigen::VectorXd un = u.colwise().norm();
  rep.maxDisplacementMm = un.maxCoeff();
  rep.meanDisplacementMm = un.mean();
  rep.minJacobian = outcome.solve.minJ;
  for (std::size_t k = 0; k < loads.summary.size(); ++k) rep.evidence += (k ? "; " : "") + loads.summary[k];
  rep.drivenNodes = loads.ids.size();
  rep.modelled = modelledSummary(opt, model.elementCount(), mo.refine, meshLabelSet, outcome.solve.iterations);

  if (opt.figures) {
    Eigen::Vector3d centre = grid.indexToPhysical(Eigen::Vector3d(grid.size[0], grid.size[1], grid.size[2]) / 2);
    for (const auto& s : rep.structures)
      if (s.label == opt.figureLabel) centre = s.predictedCog;
    const ScalarImage* background = in.intraopImage.empty() ? &warped : &intraopT1;
    std::vector<ContourLayer> contours;
    for (Label l : {Label(2), opt.figureLabel}) {
      contours.push_back({&labels, l, {255, 60, 60}});           // preop: red
      contours.push_back({&warpedLabels, l, {60, 255, 60}});     // predicted: green
      if (haveIntraopLabels) contours.push_back({&intraopLabels, l, {80, 160, 255}});  // intraop: blue
    }
    SectionOptions so;
    so.pixelMm = 0.5;  // 321 px across the 160 mm view
    writeSectionFigure(*background, contours, centre, SectionPlane::Axial, figureFiles[0], so);
    writeSectionFigure(*background, contours, centre, SectionPlane::Coronal, figureFiles[1], so);
    writeDisplacementFigure(field, contours, centre, SectionPlane::Coronal, figureFiles[2], so);
    rep.figures = {"figure_axial.png", "figure_coronal.png", "figure_displacement.png"};
  }
  stage("report", t);
  t = begin("write");
  warpFiles.get();
  meshFiles.get();
  stage("write", t);
  // The report's own files go in last (they state every stage's time, their own excluded).
  const ReportFiles rf = writeReport(rep, staging.directory(), "report");
  for (const auto& f : rf.files) staging.adopt(f.filename().string());
  outcome.written = staging.commit();
  return outcome;
}

}  // namespace brainshift
