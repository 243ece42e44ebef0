#include "pipeline/register_job.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/image_geometry_check.h"
#include "core/node_selection.h"
#include "core/stopwatch.h"
#include "core/thread_count.h"
#include "fem/boundary_conditions.h"
#include "fem/contact.h"
#include "fem/fe_model.h"
#include "image/image_io.h"
#include "image/labelmap.h"
#include "image/segmentation_io.h"
#include "mesh/image_mesher.h"
#include "mesh/mesh_io.h"
#include "mesh/rigid_surface_aabb.h"
#include "mesh/surface_io.h"
#include "pipeline/contact_surface.h"
#include "pipeline/output_names.h"
#include "pipeline/output_staging.h"
#include "pipeline/register_summary.h"
#include "pipeline/solver_run.h"
#include "pipeline/void_mapping.h"
#include "pipeline/warp_job.h"
#include "report/field_of_view.h"
#include "report/landmark_error.h"
#include "report/markups_io.h"
#include "report/registration_figures.h"
#include "report/report_tables.h"
#include "report/structure_report.h"
#include "warp/mesh_warp.h"

namespace brainshift {

namespace fs = std::filesystem;

// The defaults of RegistrationOptions (register_job.h) follow the speed-against-error
// benchmark (docs/benchmarks.md): a 5 mm mesh is on its Pareto front; the Ogden parenchyma
// beats the bi-modular law on every synthetic preset for little more solve time; the
// smoothed skull's 1 mm spacing stays close to the faceted outline and narrower than the
// interhemispheric fissure, and a finer grid costs set-up time. Newton needs the smoothed
// skull because its contact updates cycle on the faceted outline.

namespace {

// Each stage's wall time into the report, (stage, 0) and (stage, 1) to the progress
// callback, and a line per stage on stderr when verbose.
class StageLog {
 public:
  StageLog(const RegistrationOptions& o, std::vector<StageTime>& timings) : o_(o), timings_(timings) {}
  void begin(const char* name) {
    name_ = name;
    if (o_.progress) o_.progress(name, 0.0);
    t0_ = Clock::now();
  }
  void end() {
    timings_.push_back({name_, secondsSince(t0_)});
    if (o_.progress) o_.progress(name_, 1.0);
    if (o_.verbose) std::fprintf(stderr, "[register] %-8s %7.2f s\n", name_, timings_.back().seconds);
  }
  void say(const std::string& s) const {
    if (o_.verbose) std::fprintf(stderr, "[register] %s\n", s.c_str());
  }

 private:
  const RegistrationOptions& o_;
  std::vector<StageTime>& timings_;
  const char* name_ = "";
  Clock::time_point t0_;
};

// Option errors that need no input file, before any work.
void checkOptions(const RegistrationInputs& in, const RegistrationOptions& opt) {
  if (in.preopImage.empty()) throw InputError("--preop: the preop image is required");
  if (in.preopLabels.empty()) throw InputError("--labels: the preop labelmap is required");
  // Three attempts at Newton against the faceted outline stalled or cycled (docs/benchmarks.md):
  // refuse at once instead of load-stepping for many minutes without converging.
  if (opt.solver == RegistrationSolver::Newton && opt.skullContact && opt.skullSurface == SkullSurface::Faceted)
    throw InputError("--solver newton (scene model.solver) needs --skull-surface smoothed (scene model.skull_surface: "
                     "\"smoothed\") or --no-contact (scene model.skull_contact: false): Newton does not converge with the "
                     "skull contact on the faceted preop brain outline");
  checkedThreadCount(opt.threads, "RegistrationOptions::threads");
  if (!(opt.meshSizeMm > 0) || !std::isfinite(opt.meshSizeMm))
    throw InputError("--mesh-size-mm (scene model.mesh_size_mm): must be finite and > 0");
  if (!(opt.toleranceMm > 0) || !std::isfinite(opt.toleranceMm))
    throw InputError("--tolerance-mm (scene model.tolerance_mm): must be finite and > 0");
  if (!(opt.skullSpacingMm > 0)) throw InputError("--skull-spacing-mm (scene model.skull_spacing_mm): must be > 0");
  for (const auto& [l, k] : opt.relativeStiffness)
    if (!(k > 0) || !std::isfinite(k))
      throw InputError("relative stiffness of label " + std::to_string(l) +
                       " (scene model.relative_stiffness): must be positive and finite");
  if (!(opt.tumourStiffness > 0) || !std::isfinite(opt.tumourStiffness))
    throw InputError("--tumour-stiffness (scene model.tumour_stiffness): must be positive and finite");
}

// --- read --------------------------------------------------------------------------------

// The images, read on other threads while the labelmap is meshed (the mesh needs only it).
struct PendingImages {
  std::future<ScalarImage> preop;
  std::future<LabelImage> intraopLabels;
  std::future<ScalarImage> intraopT1;
};

// The images once read, and the output grid they give.
struct InputImages {
  ScalarImage preop;
  LabelImage intraopLabels;  // empty without --intraop-labels
  ScalarImage intraopT1;     // empty without --intraop-image
  bool haveIntraopLabels = false;
  bool haveIntraopT1 = false;
  ImageGeometry grid;        // the outputs' grid: the intraop image's, else the intraop labels', else the preop's

  const LabelImage* observedLabels() const { return haveIntraopLabels ? &intraopLabels : nullptr; }
};

// The labels' roles in the model, resolved against the preop labelmap.
struct ModelLabels {
  LabelPlan plan;
  std::set<Label> voids;  // meshed labels left out of the mechanics (voidLabels, and the ventricles with voidVentricles)
};

ModelLabels resolveModelLabels(const Segmentation& preop, const RegistrationInputs& in, const RegistrationOptions& opt) {
  ModelLabels m;
  if (preop.layers > 1 && !opt.labelRoles.table.empty())
    throw InputError(opt.labelRoles.names.table + ": " + in.preopLabels.string() +
                     " is a layered segmentation, whose values are its segments' order: its own segment names "
                     "give the roles (drop the table)");
  m.plan = resolveLabelRoles(opt.labelRoles, labelVoxelCounts(preop.labels), preop.names, in.preopLabels);
  if (preop.layers > 1)
    m.plan.notes.push_back(in.preopLabels.string() + ": " + std::to_string(preop.layers) +
                           " layers of overlapping segments flattened (a shared voxel goes to the tumour, then the "
                           "ventricles, the fixed end, the brain); label values are the segments' order in the file");
  const std::vector<Label> meshed = m.plan.meshed();
  m.voids = opt.voidLabels;
  if (opt.voidVentricles) m.voids.insert(m.plan.ventricles.begin(), m.plan.ventricles.end());
  for (Label l : m.voids)
    if (!std::binary_search(meshed.begin(), meshed.end(), l))
      throw InputError("void labels: label " + std::to_string(l) + " is not among the meshed labels of " +
                       in.preopLabels.string());
  if (m.voids.size() >= meshed.size()) throw InputError("void labels: every meshed label is a void");
  return m;
}

// Starts reading every input (mostly zlib inflate, so concurrently) and returns the preop
// labelmap with its labels' roles; the images arrive in `pending`. Errors are reported
// labelmap first, then the images (InputImages' wait order).
LabelImage readInputs(const RegistrationInputs& in, const RegistrationOptions& opt, PendingImages& pending,
                      ModelLabels& roles) {
  auto async = [](auto f) { return std::async(std::launch::async, f); };
  const bool haveIntraopLabels = !in.intraopLabels.empty();
  pending.preop = async([&in] { return readScalarImage(in.preopImage); });
  auto labelsRead = async([&in] { return readSegmentation(in.preopLabels, rolePriority); });
  pending.intraopLabels = async([&in, haveIntraopLabels] {
    return haveIntraopLabels ? readLabelImage(in.intraopLabels) : LabelImage{};
  });
  // The intraop image gives the output grid and the figures' background (read once, here).
  pending.intraopT1 = async([&in] { return in.intraopImage.empty() ? ScalarImage{} : readScalarImage(in.intraopImage); });
  Segmentation preop = labelsRead.get();
  LabelImage& labels = preop.labels;
  requireUsableGeometry(labels.geometry, in.preopLabels.string());
  // Before meshing: a T1 of another case (or another frame) would fail only after it.
  requireOverlap(readImageGeometry(in.preopImage), in.preopImage.string(), labels.geometry, in.preopLabels.string());
  roles = resolveModelLabels(preop, in, opt);
  requireEvidenceNearBrain(in.evidence, labels, roles.plan.meshed(), in.preopLabels.string(), opt.evidence);
  return std::move(preop.labels);
}

InputImages awaitImages(PendingImages& pending, const RegistrationInputs& in) {
  InputImages im;
  im.preop = pending.preop.get();
  im.intraopLabels = pending.intraopLabels.get();
  im.intraopT1 = pending.intraopT1.get();
  im.haveIntraopLabels = !in.intraopLabels.empty();
  im.haveIntraopT1 = !in.intraopImage.empty();
  im.grid = im.preop.geometry;
  if (im.haveIntraopT1) im.grid = im.intraopT1.geometry;
  else if (im.haveIntraopLabels) im.grid = im.intraopLabels.geometry;
  return im;
}

// --- mesh --------------------------------------------------------------------------------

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

// CGAL's sizes and labels: the options', plus the ball around the evidence when asked.
ImageMeshOptions meshOptions(const IntraopEvidence& ev, const RegistrationOptions& opt, const LabelPlan& plan) {
  ImageMeshOptions mo;
  mo.sizeMm = opt.meshSizeMm;
  mo.labels = plan.meshed();
  mo.labelSizeMm = opt.labelSizeMm;
  mo.refine = opt.refine;
  mo.maxPredictedTets = opt.maxPredictedTets;
  mo.names = {"--mesh-size-mm (scene model.mesh_size_mm)", "--label-size (scene model.label_size_mm)",
              "the label roles (--brain-labels, ..., scene model.label_roles)", "--refine-evidence-mm (scene model.refine_evidence_mm, model.refine)",
              "--max-tets (scene model.max_tets)"};
  if (opt.evidenceRefineMm > 0)
    if (const auto ball = evidenceBall(ev, 15.0, opt.evidenceRefineMm)) mo.refine.push_back(*ball);
  return mo;
}

// --- set up the model ----------------------------------------------------------------------

// Exterior nodes of the `labels` (or of the whole mesh when they have none) within
// `heightMm` above their lowest point (LPS z is superior).
std::vector<int> inferiorEndNodes(const TetMesh& mesh, const std::vector<Label>& labels, double heightMm) {
  NodeSet candidates;
  for (Label l : labels) {
    const NodeSet s = nodesOnInterface(mesh, l, 0);
    candidates.insert(candidates.end(), s.begin(), s.end());
  }
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  if (candidates.empty()) candidates = exteriorNodes(mesh);
  double zMin = INFINITY;
  for (int n : candidates) zMin = std::min(zMin, mesh.X(2, n));
  std::vector<int> out;
  for (int n : candidates)
    if (mesh.X(2, n) <= zMin + heightMm) out.push_back(n);
  return out;
}

// The mechanical problem, in the node ids of the mesh the mechanics runs on (the solid part
// with voids, else the whole mesh).
struct Mechanics {
  EvidenceLoads loads;                  // the evidence's prescribed displacements (whole-mesh ids)
  BoundaryConditions bc;                // fixed inferior end, evidence
  std::vector<std::string> conditions;  // one line per condition, for solve.json
  bool voids = false;                   // the mechanics runs on `part`
  SolidPart part;                       // voids: the solid tets and the node maps
  ContactConstraint contact;            // skull contact (none when contact.surface is null)
  std::unique_ptr<RigidSurface> skull;  // what contact.surface points to
  std::set<int> meshLabels;             // labels of the mesh's tets
  std::optional<FeModel> model;         // elements and materials

  const TetMesh& feMesh(const TetMesh& mesh) const { return voids ? part.solid : mesh; }
};

// The evidence's prescribed displacements and the fixed inferior end; the undriven, unfixed
// exterior nodes go into `contactNodes` when the skull holds them.
void holdAndDrive(const TetMesh& mesh, const RegistrationOptions& opt, const LabelPlan& plan, Mechanics& m,
                  std::vector<int>& contactNodes) {
  const std::set<int> driven(m.loads.ids.begin(), m.loads.ids.end());
  if (opt.fixedInferiorMm > 0)
    for (int n : inferiorEndNodes(mesh, plan.fixed, opt.fixedInferiorMm))
      if (!driven.count(n)) m.bc.fixedNodes.push_back(n);
  for (std::size_t k = 0; k < m.loads.ids.size(); ++k)
    m.bc.prescribed.push_back({m.loads.ids[k], m.loads.u.col(static_cast<Eigen::Index>(k)), {true, true, true}});
  m.conditions = m.loads.summary;
  if (opt.fixedInferiorMm > 0) {
    m.conditions.push_back(std::to_string(m.bc.fixedNodes.size()) + " exterior nodes fixed within " +
                           num(opt.fixedInferiorMm) + " mm of the inferior end of " + fixedEndName(plan));
  }
  if (!opt.skullContact) return;
  const std::set<int> fixed(m.bc.fixedNodes.begin(), m.bc.fixedNodes.end());
  for (int n : exteriorNodes(mesh))
    if (!driven.count(n) && !fixed.count(n)) contactNodes.push_back(n);
  const std::string form = opt.skullSurface == SkullSurface::Smoothed
                               ? "the preop brain outline smoothed (B-spline of its distance, spacing " +
                                     num(opt.skullSpacingMm) + " mm), each node at its own level"
                               : std::string("the preop brain outline");
  m.conditions.push_back(std::to_string(contactNodes.size()) + " exterior nodes in frictionless contact with " + form);
}

// Voids: the solid part, with the conditions and contact nodes renumbered into it.
void splitOffVoids(const TetMesh& mesh, const std::set<Label>& voids, Mechanics& m, std::vector<int>& contactNodes) {
  m.voids = !voids.empty();
  if (!m.voids) return;
  m.part = solidPart(mesh, voids);
  const int dropped = mapToSolid(m.part, m.bc, contactNodes);
  if (dropped > 0) m.conditions.push_back(std::to_string(dropped) + " driven nodes inside a void left undriven");
  std::string v;
  for (Label l : voids) v += (v.empty() ? "" : ", ") + std::to_string(l);
  m.conditions.push_back("label(s) " + v + " void: " + std::to_string(mesh.nodeCount() - m.part.solid.nodeCount()) +
                         " inner nodes follow the walls by harmonic extension");
}

// The skull: the preop brain outline (the whole mesh's exterior), faceted or smoothed over
// its own box; a smoothed outline passes near its nodes, not through them, so each contact
// node keeps its rest level.
void setUpSkullContact(const TetMesh& mesh, const RegistrationOptions& opt, std::vector<int> contactNodes,
                       Mechanics& m) {
  if (!opt.skullContact) return;
  m.contact.nodes = std::move(contactNodes);
  ContactSurfaceOptions co;
  co.smoothed = opt.skullSurface == SkullSurface::Smoothed;
  co.spacingMm = opt.skullSpacingMm;
  co.threads = opt.threads;
  co.gridBox = ContactSurfaceOptions::GridBox::Surface;
  co.restLevels = ContactSurfaceOptions::RestLevels::AllNodes;
  co.name = "the preop brain outline";
  m.skull = makeContactSurface(exteriorSurface(mesh), m.feMesh(mesh).X, co, m.contact);
}

Mechanics setUpMechanics(const TetMesh& mesh, const IntraopEvidence& ev, const RegistrationOptions& opt,
                         const ModelLabels& roles, const StageLog& log) {
  Mechanics m;
  m.loads = evidenceLoads(ev, mesh, opt.evidence);
  for (const auto& s : m.loads.summary) log.say(s);
  std::vector<int> contactNodes;  // whole-mesh ids until the voids are split off
  holdAndDrive(mesh, opt, roles.plan, m, contactNodes);
  splitOffVoids(mesh, roles.voids, m, contactNodes);
  setUpSkullContact(mesh, opt, std::move(contactNodes), m);
  m.meshLabels = std::set<int>(mesh.labels.data(), mesh.labels.data() + mesh.labels.size());
  std::vector<RegionMaterial> regions;
  for (int l : m.meshLabels) {
    const Label L = static_cast<Label>(l);
    if (roles.voids.count(L)) continue;
    regions.push_back({l, labelMaterial(opt, L, roles.plan.roleOf(L)), 1.0e-3});
  }
  FeModelOptions fo;
  fo.formulation = opt.element;
  fo.threads = opt.threads;
  m.model.emplace(m.feMesh(mesh), regions, fo);
  return m;
}

// --- solve -------------------------------------------------------------------------------

// Newton runs with its defaults; dynamic relaxation to the options' error bound, reporting
// its progress as the solve stage's.
SolverChoice registrationSolverChoice(const RegistrationOptions& opt) {
  SolverChoice c;
  c.kind = solverKind(opt.solver);
  c.verbose = opt.verbose;
  if (c.kind == SolverKind::DynamicRelaxation) {
    c.toleranceMm = opt.toleranceMm;
    c.toleranceName = "--tolerance-mm (scene model.tolerance_mm)";
    if (opt.progress) c.progress = [&opt](double f) { opt.progress("solve", f); };
  }
  return c;
}

// Vertex displacements of the whole mesh from the solver's (quadratic: midside nodes
// dropped; voids filled).
Eigen::Matrix3Xd meshDisplacement(const TetMesh& mesh, const Mechanics& m, const Eigen::Matrix3Xd& uFe) {
  return m.voids ? fillVoids(mesh, m.part, uFe) : Eigen::Matrix3Xd(uFe.leftCols(mesh.nodeCount()));
}

void writeJson(const nlohmann::json& j, const fs::path& path) {
  writeAtomically(path, [&](const fs::path& tmp) {
    std::ofstream f(tmp);
    f << j.dump(2) << "\n";
    if (!f) throw OutputError(path.string() + ": write failed");
  });
}

// After a failed solve only solve.json is written: the commit removes every other file of an
// earlier run, so that nothing remains beside it looking valid.
std::vector<fs::path> commitSolveJsonOnly(OutputStaging& staging) { return staging.commit(); }

// --- warp --------------------------------------------------------------------------------

std::string vacatedNote(std::size_t voxels) {
  return std::to_string(voxels) + " voxels the brain vacated (inside the preop mesh, outside the deformed one, e.g. "
         "under the craniotomy) resample from 1 mm outside the preop brain outline (the CSF or bone there), in the "
         "displacement field as in the warped T1 and labels";
}

// --- report and write ----------------------------------------------------------------------

// The files written while the report is computed, on three threads: the images and
// resampling fields; the modelling field; the meshes. Files are named before the threads
// start (the staging list is touched by one thread at a time; writeWarpOutputs names its
// own before it writes, the others are named here).
class BackgroundWrites {
 public:
  BackgroundWrites(const WarpResult& w, const std::vector<SegmentInfo>& segments, const TetMesh& mesh,
                   const TetMesh& deformed, const Eigen::Matrix3Xd& u, const ImageGeometry& preopGrid,
                   const fs::path& preopVtu, const fs::path& intraopVtu, OutputStaging& staging) {
    const fs::path h5 = staging.file(output_names::modelingH5), nrrd = staging.file(output_names::modelingNrrd);
    warp_ = std::async(std::launch::async, [&w, &segments, &staging] { writeWarpOutputs(w, segments, staging); });
    modeling_ = std::async(std::launch::async,
                           [&mesh, &u, preopGrid, h5, nrrd] { writeModelingField(mesh, u, preopGrid, h5, nrrd); });
    meshes_ = std::async(std::launch::async, [&mesh, &deformed, &u, preopVtu, intraopVtu] {
      MeshFields mf;
      mf.point.push_back({"displacement", u});
      writeMeshVtu(mesh, preopVtu, mf);
      writeMeshVtu(deformed, intraopVtu, mf);
    });
  }
  // Waits for all, rethrowing their errors (a destroyed future waits too, e.g. on a throw).
  void wait() {
    warp_.get();
    modeling_.get();
    meshes_.get();
  }

 private:
  std::future<void> warp_, modeling_, meshes_;
};

std::vector<StructureSpec> structureSpecs(const std::vector<SegmentInfo>& segments) {
  std::vector<StructureSpec> specs;
  for (const auto& s : segments) specs.push_back({s.value, s.name});
  return specs;
}

// Landmark errors through the field, when the evidence has landmark pairs (else none).
std::vector<LandmarkError> landmarkReport(const IntraopEvidence& ev, const DisplacementImage& field) {
  if (ev.preopLandmarks.empty()) return {};
  return landmarkErrors(readPointList(ev.preopLandmarks), readPointList(ev.intraopLandmarks), field,
                        ev.preopLandmarks.string(), ev.intraopLandmarks.string());
}

// The report's summary of the solved state: displacement, min J, evidence, driven nodes.
void summariseSolution(RegistrationReport& rep, const Eigen::Matrix3Xd& u, const SolveReport& solve,
                       const EvidenceLoads& loads) {
  const Eigen::VectorXd un = u.colwise().norm();
  rep.maxDisplacementMm = un.maxCoeff();
  rep.meanDisplacementMm = un.mean();
  rep.minJacobian = solve.minJ;
  for (std::size_t k = 0; k < loads.summary.size(); ++k) rep.evidence += (k ? "; " : "") + loads.summary[k];
  rep.drivenNodes = loads.ids.size();
}

// The figures through the figure label's predicted COG, over the intraop T1 (else the
// warped preop T1), with the ventricles' and the figure label's contours.
void writeFigures(RegistrationReport& rep, const RegistrationOptions& opt, const LabelPlan& plan, const LabelImage& labels,
                  const InputImages& images, const WarpResult& w, const std::array<fs::path, 3>& files) {
  RegistrationFigures f;
  f.background = images.haveIntraopT1 ? &images.intraopT1 : &w.warped;
  f.field = &w.field;
  f.preopLabels = &labels;
  f.predictedLabels = &w.warpedLabels;
  f.intraopLabels = images.observedLabels();
  const Label figureLabel = opt.figureLabel ? *opt.figureLabel : !plan.tumour.empty() ? plan.tumour.front() : plan.brain.front();
  f.contourLabels = plan.ventricles;
  if (std::find(f.contourLabels.begin(), f.contourLabels.end(), figureLabel) == f.contourLabels.end())
    f.contourLabels.push_back(figureLabel);
  f.centre = figureCentre(rep.structures, figureLabel, images.grid);
  for (const auto& s : rep.structures)
    if (s.label == figureLabel) f.centreName = "predicted " + s.name + " COG";
  writeRegistrationFigures(f, files);
  rep.figures.assign(output_names::figures.begin(), output_names::figures.end());
}

}  // namespace

SolverKind solverKind(RegistrationSolver s) {
  return s == RegistrationSolver::Newton ? SolverKind::Newton : SolverKind::DynamicRelaxation;
}

Material labelMaterial(const RegistrationOptions& o, Label l, LabelRole role) {
  if (const auto it = o.materials.find(l); it != o.materials.end()) return it->second;
  if (role == LabelRole::Ventricles && o.ventricleMaterial) return *o.ventricleMaterial;
  const auto k = o.relativeStiffness.find(l);
  const double factor = k != o.relativeStiffness.end() ? k->second : role == LabelRole::Tumour ? o.tumourStiffness : 1.0;
  return factor == 1.0 ? o.parenchyma : scaledStiffness(o.parenchyma, factor);
}

RegistrationOutcome runRegistration(const RegistrationInputs& in, const RegistrationOptions& opt, const fs::path& outDir) {
  checkOptions(in, opt);
  // First, so that an unwritable or busy --out is refused before any work.
  OutputStaging staging(outDir, {output_names::registration.begin(), output_names::registration.end()});
  RegistrationOutcome outcome;
  RegistrationReport& rep = outcome.report;
  StageLog log(opt, rep.timings);

  log.begin("read");
  PendingImages pending;
  ModelLabels roles;
  const LabelImage labels = readInputs(in, opt, pending, roles);
  for (const auto& note : roles.plan.notes) log.say(note);
  log.end();

  log.begin("mesh");
  const ImageMeshOptions meshing = meshOptions(in.evidence, opt, roles.plan);
  const TetMesh mesh = meshLabelImage(labels, meshing);
  log.end();
  log.say(std::to_string(mesh.nodeCount()) + " nodes, " + std::to_string(mesh.tetCount()) + " tets");

  log.begin("setup");
  const InputImages images = awaitImages(pending, in);  // read while CGAL meshed on one core
  const Mechanics mech = setUpMechanics(mesh, in.evidence, opt, roles, log);
  log.end();

  log.begin("solve");
  Eigen::Matrix3Xd uFe;
  outcome.solve = runSolver(registrationSolverChoice(opt), *mech.model, mech.bc, mech.contact, uFe);
  const Eigen::Matrix3Xd u = meshDisplacement(mesh, mech, uFe);
  log.end();
  log.say(outcome.solve.message);

  writeJson(solveJson(outcome.solve, mech.loads, mech.conditions, mech.model->nodeCount(), mech.model->elementCount(), opt),
            staging.file(output_names::solveJson));
  if (!outcome.solve.converged()) {
    outcome.written = commitSolveJsonOnly(staging);
    return outcome;
  }

  log.begin("warp");
  const WarpResult w = warpStage(mesh, u, images.grid, images.preop, &labels, opt.interpolation);
  if (w.vacatedVoxels > 0) rep.notes.push_back(vacatedNote(w.vacatedVoxels));
  log.end();

  // The report is computed while the warp outputs and the meshes are written; "write" is
  // the writing left after it.
  // Every present label gets a named segment; the report's structures are the meshed ones.
  std::vector<Label> present = roles.plan.meshed();
  present.insert(present.end(), roles.plan.outside.begin(), roles.plan.outside.end());
  std::sort(present.begin(), present.end());
  const std::vector<SegmentInfo> segments = segmentInfos(present, roles.plan.names);
  const fs::path preopVtu = staging.file(output_names::meshPreop), intraopVtu = staging.file(output_names::meshIntraop);
  std::array<fs::path, 3> figureFiles;
  if (opt.figures)
    for (std::size_t k = 0; k < figureFiles.size(); ++k) figureFiles[k] = staging.file(output_names::figures[k]);
  TetMesh deformed = mesh;
  deformed.X += u;
  log.begin("report");
  BackgroundWrites writes(w, segments, mesh, deformed, u, images.preop.geometry, preopVtu, intraopVtu, staging);
  rep.caseName = "brainshift registration of " + in.preopImage.filename().string();
  rep.structures = structureReports(labels, w.warpedLabels, images.observedLabels(),
                                    structureSpecs(segmentInfos(roles.plan.meshed(), roles.plan.names)));
  for (const auto& note : roles.plan.notes) rep.notes.push_back(note);
  for (auto& note : restrictToFieldOfView(rep.structures, w.warpedLabels, w.field, deformed))
    rep.notes.push_back(std::move(note));
  rep.landmarks = landmarkReport(in.evidence, w.field);
  summariseSolution(rep, u, outcome.solve, mech.loads);
  rep.modelled = modelledSummary(opt, roles.plan, roles.voids, mech.model->elementCount(), meshing.refine,
                                 mech.meshLabels, outcome.solve.iterations);
  if (opt.figures) writeFigures(rep, opt, roles.plan, labels, images, w, figureFiles);
  log.end();

  log.begin("write");
  writes.wait();
  log.end();
  // The report's own files go in last (they state every stage's time, their own excluded).
  const ReportFiles rf = writeReport(rep, staging.directory(), output_names::reportBase);
  for (const auto& f : rf.files) staging.adopt(f.filename().string());
  outcome.written = staging.commit();
  return outcome;
}

}  // namespace brainshift
