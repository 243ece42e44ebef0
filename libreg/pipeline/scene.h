#pragma once
// The scene file (JSON): mesh, materials per label, boundary conditions, solver, outputs.
// docs/scene.md is the reference. Parsing checks everything it can without the mesh;
// resolveScene() checks the rest once the mesh is known.
#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/node_selection.h"
#include "core/tet_mesh.h"
#include "fem/explicit_dynamics.h"
#include "fem/fe_model.h"
#include "fem/newton_solver.h"
#include "materials/material.h"
#include "mesh/image_mesher.h"
#include "pipeline/solver_run.h"

namespace brainshift {

/// Where the mesh comes from: a .vtu file, or a labelmap meshed with CGAL.
struct SceneMesh {
  std::filesystem::path file;       ///< .vtu mesh (empty when meshing a labelmap)
  std::filesystem::path labelmap;   ///< labelmap to mesh (empty when reading a file)
  ImageMeshOptions meshing;         ///< sizes and labels for the labelmap
};

/// Material of a set of labels.
struct SceneMaterial {
  std::vector<int> labels;          ///< mesh labels this material applies to
  Material material;                ///< constitutive model
  double densityKgM3 = 1000.0;      ///< ρ0, kg/m³ (converted in core/units.h)
};

/// A node selector: a tree of geometric/label predicates, resolved on the mesh.
struct NodeSelector {
  enum class Kind { Surface, Label, Box, Sphere, Plane, File, AllOf, AnyOf, All };
  Kind kind = Kind::All;
  int a = 0, b = 0;                        ///< Surface: labels either side (0 = exterior); Label: a
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), q = Eigen::Vector3d::Zero();  ///< Box lo/hi; Sphere/Plane point, Plane normal
  double radius = 0;                       ///< Sphere radius, mm
  std::filesystem::path file;              ///< File: node ids (first column of a displacement file)
  std::vector<NodeSelector> children;      ///< AllOf / AnyOf
  std::vector<NodeSelector> except;        ///< nodes removed from the result
  std::string where;                       ///< scene key path, for error messages
};

/// One boundary condition or load.
struct SceneBoundaryCondition {
  enum class Type { Fixed, Displacement, DisplacementFile, Force, Pressure, Gravity, Contact };
  Type type = Type::Fixed;
  NodeSelector nodes;                      ///< Fixed / Displacement / Force / Contact
  Eigen::Vector3d value = Eigen::Vector3d::Zero();  ///< Displacement mm; Force µN total (spread evenly); Gravity mm/s²
  double pressure = 0;                     ///< Pressure, Pa (positive pushes into the solid)
  int surfaceA = 0, surfaceB = 0;          ///< Pressure: facets between these labels
  std::filesystem::path file;              ///< DisplacementFile: `id ux uy uz` lines; Contact: rigid surface (.vtp/.vtk/.stl), empty = mesh exterior
  bool smoothed = false;                   ///< Contact: the surface as the C² B-spline of its distance (SmoothedSurface), for Newton
  double spacingMm = 1.0;                  ///< Contact, smoothed: grid spacing of that B-spline, mm
  std::string where;                       ///< scene key path, for error messages
};

/// Solver choice and its tolerances (scene key "solver"; the spellings are docs/scene.md's).
struct SceneSolver {
  SolverKind type = SolverKind::DynamicRelaxation;  ///< "type": "dynamic-relaxation" | "newton" | "explicit"
  /// "element": "averaged-pressure" (NodalAveragedPressure) | "linear" | "quadratic"
  TetFormulation element = TetFormulation::NodalAveragedPressure;
  double toleranceMm = 0.01;                ///< DR: bound on the displacement error, mm
  int maxIterations = 0;                    ///< 0 = solver default
  int loadSteps = 0;                        ///< Newton: initial load steps (0 = adaptive default)
  double maxFactorGb = 0;                   ///< Newton: largest predicted Cholesky factor, GB (0 = ¾ of MemAvailable)
  int factorThreads = 0;                    ///< Newton: threads of the Cholesky factorisation (0 = automatic)
  /// Newton: "auto" (iterative for averaged-pressure tets, else direct), "direct", "iterative"
  NewtonLinearSolver linearSolver = NewtonLinearSolver::Auto;
  double durationS = 0;                     ///< explicit dynamics: simulated time, s
  double dampingPerS = 0;                   ///< explicit dynamics: mass-proportional damping, 1/s
  /// explicit dynamics: time history of loads and displacements: "smooth" (SmoothRamp) |
  /// "linear" (LinearRamp) | "step" (Constant)
  TimeHistory::Shape rampShape = TimeHistory::Shape::SmoothRamp;
  double rampS = 0;                         ///< explicit dynamics: ramp duration, s (0 = duration_s; then hold)
  double rampRateMmS = 0;                   ///< explicit dynamics: linear ramp at this rate of the largest prescribed |u|, mm/s (0 = use rampS)
  double massScale = 1;                     ///< explicit dynamics: density multiplier (mass scaling for quasi-static rates)
  double historyIntervalS = 0;              ///< explicit dynamics: time between history samples, s (0 = duration_s/1000)
  int threads = 0;                          ///< 0 = all cores
};

/// What to write (paths relative to the --out directory unless absolute).
struct SceneOutputs {
  std::string result = "result.vtu";        ///< deformed state: point data displacement, cell data J, E, σ
  std::string report = "solve.json";        ///< the solver report
  std::string history = "history.tsv";      ///< explicit dynamics: reaction force and kinetic energy vs time (+ .schema.tsv)
};

/// A parsed scene. Paths are absolute (resolved against the scene file's directory).
struct Scene {
  std::filesystem::path source;             ///< the scene file
  SceneMesh mesh;
  std::vector<SceneMaterial> materials;
  std::vector<SceneBoundaryCondition> boundaryConditions;
  SceneSolver solver;
  SceneOutputs outputs;
};

/// Reads and validates a scene file. Throws InputError naming the file and key:
/// unknown key, wrong type, missing file, ν ≥ 0.5, E ≤ 0, α = 0, no boundary condition at all, ...
Scene readScene(const std::filesystem::path& path);

/// Parses a scene from JSON text (`source` names it in messages and anchors relative paths).
Scene parseScene(const std::string& text, const std::filesystem::path& source);

/// Node ids selected on `mesh`. Throws InputError (naming the selector) when empty.
NodeSet resolveSelector(const NodeSelector& selector, const TetMesh& mesh);

/// The boundary conditions of a scene resolved on its mesh: per-node data for the solver.
struct SceneLoads {
  NodeSet fixed;                            ///< nodes with u = 0
  std::vector<int> prescribedIds;           ///< nodes with a prescribed displacement (disjoint from fixed)
  Eigen::Matrix3Xd prescribedU;             ///< 3×prescribedIds.size(), mm
  Eigen::Matrix3Xd nodalForce;              ///< 3×N external nodal forces of `force` conditions, µN
  /// Pressure conditions: facet ids (mesh.facets) with the pressure on each, Pa, signed so
  /// that it pushes into the facet's owning tet (labels(0) side); loads need the FE model.
  std::vector<std::pair<std::vector<int>, double>> pressures;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< body acceleration, mm/s²
  bool hasContact = false;                  ///< a contact condition is present
  NodeSet contactNodes;                     ///< nodes kept inside the rigid surface (free nodes only)
  std::filesystem::path contactSurface;     ///< rigid surface file, when not the mesh exterior
  bool contactMeshExterior = false;         ///< the rigid surface is the mesh's own exterior (preop outline)
  bool contactSmoothed = false;             ///< the rigid surface is smoothed (C² B-spline of its distance)
  double contactSpacingMm = 1.0;            ///< its grid spacing, mm
  std::vector<std::string> summary;         ///< one line per condition: what it selected
};

/// Resolves every boundary condition of `scene` on `mesh`. Throws InputError naming the
/// condition: empty selection, a node both fixed and prescribed (or prescribed twice),
/// a mesh label without material, a material label absent from the mesh.
SceneLoads resolveScene(const Scene& scene, const TetMesh& mesh);

}  // namespace brainshift
