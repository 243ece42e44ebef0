#pragma once
// `brainshift solve`: scene → mesh → FE model → solve (static, or explicit dynamics) → result.vtu + solve.json.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "fem/boundary_conditions.h"
#include "fem/contact.h"
#include "fem/explicit_dynamics.h"
#include "fem/fe_model.h"
#include "fem/solve_report.h"
#include "pipeline/scene.h"
#include "pipeline/solver_run.h"

namespace brainshift {

/// What a solve job did, for solve.json and the CLI.
struct SolveJobReport {
  SolveReport solve;                     ///< the solver's report (status, iterations, error, min J, phases)
  std::string solver;                    ///< solver used
  std::string element;                   ///< element formulation used
  int nodes = 0;                         ///< mesh nodes
  int tets = 0;                          ///< mesh tets
  double maxDisplacementMm = 0;          ///< max |u| at the returned state
  std::vector<std::string> conditions;   ///< one line per boundary condition: what it selected
  std::vector<PhaseTime> stages;         ///< wall time of mesh, setup, solve, write
  std::vector<std::string> written;      ///< files written
};

/// The scene's materials as FE regions (densities converted to internal units).
std::vector<RegionMaterial> sceneRegions(const Scene& scene);
/// Resolved scene loads in the solvers' form (pressures become consistent nodal loads of `model`).
BoundaryConditions sceneBoundaryConditions(const SceneLoads& loads, const FeModel& model, const TetMesh& mesh);
/// The solver choice of scene.solver. Dynamic relaxation: its tolerance; Newton: its load
/// steps, factor limit and threads, linear solver; explicit dynamics: end time, damping,
/// ramp (ramp_rate_mm_s: over the largest prescribed |u| of `bc`), mass scaling, history
/// sampling; max_iterations for all three (0: the solver's default). Throws InputError
/// naming the scene for ramp_rate_mm_s without a non-zero prescribed displacement.
SolverChoice sceneSolverChoice(const Scene& scene, const BoundaryConditions& bc, bool verbose);
/// The scene's contact surface (null without contact), smoothed when the condition asks for
/// it over the mesh's box grown by a fifth on every side; `contact` gets it, the contact
/// nodes and, smoothed, their levels (nodes on the faceted surface keep their own level, the
/// others meet the smoothed one; makeContactSurface). Throws InputError for a surface file
/// that does not overlap the mesh or is not a closed surface.
std::unique_ptr<RigidSurface> sceneContact(const SceneLoads& loads, const TetMesh& mesh, int threads,
                                           ContactConstraint& contact);
/// Element formulation of scene.solver.
TetFormulation sceneFormulation(const Scene& scene);

/// Runs the scene and writes its outputs into `outDir` (created if missing), each file
/// atomically. solve.json is always written; result.vtu only when the solve converged, so a
/// failed solve never leaves a result that looks valid. Throws InputError on bad input.
SolveJobReport runSolveJob(const Scene& scene, const std::filesystem::path& outDir, bool verbose);

}  // namespace brainshift
