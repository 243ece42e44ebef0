#include "pipeline/solve_job.h"

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/image_geometry_check.h"
#include "core/stopwatch.h"
#include "core/units.h"
#include "fem/boundary_conditions.h"
#include "fem/explicit_dynamics.h"
#include "fem/fe_model.h"
#include "fem/surface_load.h"
#include "image/image_io.h"
#include "mesh/image_mesher.h"
#include "mesh/mesh_io.h"
#include "mesh/rigid_surface_aabb.h"
#include "mesh/surface_io.h"
#include "pipeline/contact_surface.h"
#include "pipeline/output_staging.h"
#include "pipeline/result_fields.h"
#include "report/tsv_table.h"

namespace brainshift {
namespace {

nlohmann::json toJson(const SolveJobReport& r) {
  nlohmann::json phases = nlohmann::json::object(), stages = nlohmann::json::object();
  for (const auto& p : r.solve.timings) phases[p.name] = p.seconds;
  for (const auto& p : r.stages) stages[p.name] = p.seconds;
  nlohmann::json j = {
      {"status", toString(r.solve.status)},
      {"converged", r.solve.converged()},
      {"message", r.solve.message},
      {"solver", r.solver},
      {"element", r.element},
      {"iterations", r.solve.iterations},
      {"error_estimate_mm", r.solve.errorEstimate},
      {"residual_uN", r.solve.residual},
      {"min_J", r.solve.minJ},
      {"max_displacement_mm", r.maxDisplacementMm},
      {"nodes", r.nodes},
      {"tets", r.tets},
      {"boundary_conditions", r.conditions},
      {"solver_phases_s", phases},
      {"stages_s", stages},
      {"files", r.written}};
  if (r.solve.invertedElement >= 0)
    j["inverted_element"] = {{"id", r.solve.invertedElement},
                             {"reference_centroid_lps_mm",
                              {r.solve.invertedPosition[0], r.solve.invertedPosition[1], r.solve.invertedPosition[2]}}};
  return j;
}

// Reaction force and kinetic energy vs time, in the scene's units (N, J).
Table historyTable(const std::vector<ExplicitSample>& h) {
  Table t;
  t.columns = {{"time_s", "double", "time", "simulated time", "s"},
               {"time_step_s", "double", "time step", "explicit time step in use", "s"},
               {"reaction_x_N", "double", "reaction x", "force of the supports on the moving prescribed nodes, LPS x", "N"},
               {"reaction_y_N", "double", "reaction y", "force of the supports on the moving prescribed nodes, LPS y", "N"},
               {"reaction_z_N", "double", "reaction z", "force of the supports on the moving prescribed nodes, LPS z", "N"},
               {"kinetic_energy_J", "double", "kinetic energy", "1/2 sum m |v|^2", "J"}};
  for (const auto& s : h)  // µN → N, µJ → J
    t.rows.push_back({formatCell(s.time, 9), formatCell(s.timeStep), formatCell(s.reaction.x() * 1e-6),
                      formatCell(s.reaction.y() * 1e-6), formatCell(s.reaction.z() * 1e-6), formatCell(s.kinetic * 1e-6)});
  return t;
}

// Explicit dynamics of scene.solver: end time, damping, mass scaling, the ramp of every
// load and prescribed displacement, history sampling.
ExplicitDynamicsOptions explicitOptions(const Scene& scene, const BoundaryConditions& bc) {
  const SceneSolver& v = scene.solver;
  ExplicitDynamicsOptions o;
  o.endTime = v.durationS;
  o.damping = v.dampingPerS;
  o.massScale = v.massScale;
  TimeHistory h;
  h.shape = v.rampShape;
  h.rampTime = v.rampS > 0 ? v.rampS : v.durationS;
  if (v.rampRateMmS > 0) {
    double umax = 0;
    for (const auto& p : bc.prescribed) umax = std::max(umax, p.u.norm());
    if (!(umax > 0))
      throw InputError(scene.source.string() + ": solver: ramp_rate_mm_s needs a non-zero prescribed displacement");
    h.rampTime = umax / v.rampRateMmS;
  }
  o.displacementHistory = o.loadHistory = h;
  o.history.enabled = true;
  o.history.interval = v.historyIntervalS > 0 ? v.historyIntervalS : v.durationS / 1000;
  return o;
}

// The scene's labelmap, its geometry checked naming the file, meshed with the scene's sizes.
TetMesh meshSceneLabelmap(const SceneMesh& m) {
  const LabelImage labels = readLabelImage(m.labelmap);
  requireUsableGeometry(labels.geometry, m.labelmap.string());
  return meshLabelImage(labels, m.meshing);
}

}  // namespace

SolverChoice sceneSolverChoice(const Scene& scene, const BoundaryConditions& bc, bool verbose) {
  const SceneSolver& v = scene.solver;
  SolverChoice c;
  c.kind = v.type;
  c.verbose = verbose;
  if (v.maxIterations > 0) c.maxIterations = v.maxIterations;
  switch (v.type) {
    case SolverKind::DynamicRelaxation:
      c.toleranceMm = v.toleranceMm;
      c.toleranceName = scene.source.string() + ": solver.tolerance_mm";
      break;
    case SolverKind::Newton:
      if (v.loadSteps > 0) c.loadSteps = v.loadSteps;
      c.maxFactorBytes = v.maxFactorGb * 1e9;
      c.factorThreads = v.factorThreads;
      c.linearSolver = v.linearSolver;
      break;
    case SolverKind::Explicit:
      c.explicitDynamics = explicitOptions(scene, bc);
      break;
  }
  return c;
}

std::unique_ptr<RigidSurface> sceneContact(const SceneLoads& loads, const TetMesh& mesh, int threads,
                                           ContactConstraint& contact) {
  contact = {};
  if (!loads.hasContact) return nullptr;
  const TriangleSurface triangles = loads.contactMeshExterior ? exteriorSurface(mesh) : readSurface(loads.contactSurface);
  contact.nodes = loads.contactNodes;
  ContactSurfaceOptions o;
  o.smoothed = loads.contactSmoothed;
  o.spacingMm = loads.contactSpacingMm;
  o.threads = threads;
  o.gridBox = ContactSurfaceOptions::GridBox::AroundNodes;
  o.restLevels = ContactSurfaceOptions::RestLevels::NodesOnFacets;
  o.name = "boundary condition contact: surface_file " + loads.contactSurface.string();
  return makeContactSurface(triangles, mesh.X, o, contact);
}

TetFormulation sceneFormulation(const Scene& scene) { return scene.solver.element; }

std::vector<RegionMaterial> sceneRegions(const Scene& scene) {
  std::vector<RegionMaterial> regions;
  for (const auto& m : scene.materials)
    for (int l : m.labels) regions.push_back({l, m.material, units::densityFromKgPerM3(m.densityKgM3)});
  return regions;
}

BoundaryConditions sceneBoundaryConditions(const SceneLoads& loads, const FeModel& model, const TetMesh& mesh) {
  BoundaryConditions bc;
  bc.fixedNodes = loads.fixed;
  for (std::size_t k = 0; k < loads.prescribedIds.size(); ++k)
    bc.prescribed.push_back({loads.prescribedIds[k], loads.prescribedU.col(static_cast<Eigen::Index>(k)), {true, true, true}});
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, model.nodeCount());
  f.leftCols(loads.nodalForce.cols()) = loads.nodalForce;
  for (const auto& [facets, p] : loads.pressures) f += pressureLoad(model, mesh, facets, p);
  for (Eigen::Index i = 0; i < f.cols(); ++i)
    if (!f.col(i).isZero(0)) bc.forces.push_back({static_cast<int>(i), f.col(i)});
  bc.gravity = loads.gravity;
  return bc;
}

SolveJobReport runSolveJob(const Scene& scene, const std::filesystem::path& outDir, bool verbose) {
  // The outputs are one set (an earlier run's result.vtu does not survive a failed solve),
  // and the directory is taken first, so that an unwritable or busy --out fails before work.
  const SceneOutputs& names = scene.outputs;
  std::vector<std::string> owned = {names.result, names.report};
  if (!names.history.empty()) owned.insert(owned.end(), {names.history, schemaPathFor(names.history).string()});
  OutputStaging staging(outDir, owned);
  SolveJobReport rep;
  auto t = Clock::now();
  TetMesh mesh = scene.mesh.file.empty() ? meshSceneLabelmap(scene.mesh) : readMeshVtu(scene.mesh.file);
  rep.stages.push_back({"mesh", secondsSince(t)});
  rep.nodes = mesh.nodeCount();
  rep.tets = mesh.tetCount();

  t = Clock::now();
  const SceneLoads loads = resolveScene(scene, mesh);
  rep.conditions = loads.summary;
  ContactConstraint contact;
  const std::unique_ptr<RigidSurface> skull = sceneContact(loads, mesh, scene.solver.threads, contact);
  FeModelOptions mo;
  mo.formulation = scene.solver.element;
  mo.threads = scene.solver.threads;
  const FeModel model(mesh, sceneRegions(scene), mo);
  const BoundaryConditions bc = sceneBoundaryConditions(loads, model, mesh);
  rep.stages.push_back({"setup", secondsSince(t)});

  t = Clock::now();
  Eigen::Matrix3Xd u;
  std::vector<ExplicitSample> history;
  rep.solver = toString(scene.solver.type);
  rep.element = elementName(scene.solver.element);
  rep.solve = runSolver(sceneSolverChoice(scene, bc, verbose), model, bc, contact, u, &history);
  rep.stages.push_back({"solve", secondsSince(t)});

  t = Clock::now();
  const Eigen::Matrix3Xd uv = u.leftCols(mesh.nodeCount());  // vertices (quadratic: drop midside nodes)
  rep.maxDisplacementMm = uv.colwise().norm().maxCoeff();
  if (rep.solve.converged()) {
    const TetResultFields f = computeTetFields(mesh, uv, scene.materials);
    MeshFields fields;
    fields.point.push_back({"displacement", uv});
    fields.cell.push_back({"J", f.J.transpose()});
    fields.cell.push_back({"green_strain", f.green});
    fields.cell.push_back({"cauchy_stress", f.cauchy});
    writeMeshVtu(mesh, staging.file(names.result), fields);
    rep.written.push_back((outDir / names.result).string());
  }
  // A failed run's history stops at the failure: like result.vtu, written only on success.
  if (rep.solve.converged() && scene.solver.type == SolverKind::Explicit && !names.history.empty()) {
    const std::string schema = schemaPathFor(names.history).string();
    writeTsvTable(historyTable(history), staging.file(names.history));
    staging.adopt(schema);
    rep.written.push_back((outDir / names.history).string());
    rep.written.push_back((outDir / schema).string());
  }
  rep.written.push_back((outDir / names.report).string());
  rep.stages.push_back({"write", secondsSince(t)});
  const nlohmann::json j = toJson(rep);
  writeAtomically(staging.file(names.report), [&](const std::filesystem::path& tmp) {
    std::ofstream f(tmp);
    f << j.dump(2) << "\n";
    if (!f) throw OutputError((outDir / names.report).string() + ": write failed");
  });
  staging.commit();
  return rep;
}

}  // namespace brainshift
