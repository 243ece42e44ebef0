#pragma once
// `brainshift register`: preop labels → mesh → loads from intraop evidence → solve (skull
// contact, brainstem end fixed) → dense resampling field → warped preop T1 and labels →
// report (DESIGN.md §2). Each stage is a library call; this chains and times them.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/image_grid.h"
#include "fem/fe_model.h"
#include "fem/solve_report.h"
#include "materials/material.h"
#include "materials/neo_hookean.h"
#include "mesh/image_mesher.h"
#include "pipeline/intraop_evidence.h"
#include "pipeline/label_roles.h"
#include "pipeline/solver_run.h"
#include "report/registration_report.h"
#include "warp/resample.h"

namespace brainshift {

/// Input files. All images LPS with their own geometry; they need not share a grid.
struct RegistrationInputs {
  std::filesystem::path preopImage;     ///< preop T1 (.nrrd/.nii.gz/.mha)
  std::filesystem::path preopLabels;    ///< preop labelmap (integer .nrrd/.nii.gz)
  IntraopEvidence evidence;             ///< what drives the model
  std::filesystem::path intraopLabels;  ///< observed intraop labelmap (optional: report only, never a load)
  std::filesystem::path intraopImage;   ///< image whose grid the outputs use (optional; else intraopLabels', else the preop grid)
};

/// The solver a registration runs.
enum class RegistrationSolver {
  DynamicRelaxation,  ///< explicit, matrix-free, stopped by the displacement error bound toleranceMm
  Newton              ///< consistent tangent, CHOLMOD; converged to round-off (the reference; slow)
};

/// The rigid surface of the skull contact.
enum class SkullSurface {
  Faceted,   ///< the preop brain outline's triangles (closest-point projection; dynamic relaxation only)
  Smoothed,  ///< the tricubic B-spline of the outline's signed distance (C²: Newton converges on it; SmoothedSurface)
};

/// Model and output choices, with their defaults (register_job.cpp gives the reasons for them).
struct RegistrationOptions {
  double meshSizeMm = 5.0;                 ///< CGAL cell size, mm
  std::map<Label, double> labelSizeMm;     ///< per-label cell size overriding meshSizeMm, mm
  std::vector<RefinementBall> refine;      ///< LPS balls meshed finer (local refinement)
  double maxPredictedTets = 2e7;           ///< refuse meshing when more tets are predicted (ImageMeshOptions::maxPredictedTets)
  double evidenceRefineMm = 0;             ///< > 0: cell size within the ball around the evidence (surface or landmarks) plus 15 mm, mm
  TetFormulation element = TetFormulation::NodalAveragedPressure;  ///< element (Linear locks near ν = 0.5; Quadratic is the 10-node reference)
  RegistrationSolver solver = RegistrationSolver::DynamicRelaxation;  ///< solver
  int threads = 0;                         ///< element-loop threads (0: automatic)
  /// Which labels are the brain, tumour, ventricles and fixed end (label_roles.h); every
  /// label the roles leave out is outside the model.
  LabelRoleOptions labelRoles;
  /// Material per label, overriding its role's: a brain or fixed-end label gets `parenchyma`,
  /// a tumour label `parenchyma` × `tumourStiffness`, a ventricle label `ventricleMaterial`.
  std::map<Label, Material> materials;
  /// Per-label stiffness factors on `parenchyma` (scaledStiffness), overriding the tumour's
  /// `tumourStiffness` for the labels listed.
  std::map<Label, double> relativeStiffness;
  /// Tumour labels get the parenchyma's law this many times stiffer (DESIGN.md §6), whichever
  /// law the parenchyma uses.
  double tumourStiffness = 3.0;
  /// Ventricle labels' law (DESIGN.md §6 literature values: soft and compressible);
  /// nothing: the parenchyma's.
  std::optional<Material> ventricleMaterial = Material(NeoHookean::fromYoungPoisson(100.0, 0.1));
  /// Material of meshed labels not in `materials`: Ogden, the seed's brain law (E 1200 Pa,
  /// α = −4.7, ν 0.49).
  Material parenchyma = Ogden::fromYoungPoisson(1200.0, -4.7, 0.49);
  /// Meshed labels left out of the mechanics (fluid-filled cavities, e.g. ventricles as
  /// voids): their walls move freely, and their inner nodes follow the walls by harmonic
  /// extension so that the warp stays defined inside them.
  std::set<Label> voidLabels;
  bool voidVentricles = false;             ///< every ventricle label is a void (as if listed in voidLabels)
  double fixedInferiorMm = 10.0;           ///< exterior nodes within this height of the lowest point of the fixed-end labels (none: of the mesh) are fixed, mm; 0: none (the evidence and the skull alone hold the brain)
  bool skullContact = true;                ///< undriven exterior nodes slide frictionlessly inside the preop brain outline
  /// The outline's form in the contact. Newton needs Smoothed: runRegistration refuses
  /// Newton with Faceted contact (InputError).
  SkullSurface skullSurface = SkullSurface::Faceted;
  /// Smoothed: B-spline grid spacing, mm (> 0). The outline's edges are rounded over ~2
  /// spacings; a finer grid takes longer to set up.
  double skullSpacingMm = 1.0;
  double toleranceMm = 0.01;               ///< dynamic-relaxation displacement error bound, mm
  EvidenceOptions evidence;                ///< surface projection limits
  Interpolation interpolation = Interpolation::Linear;  ///< T1 resampling
  std::optional<Label> figureLabel;        ///< sections of the figures pass through this label's COG; nothing: the first tumour label's, else the first brain label's
  bool figures = true;                     ///< write PNG figures
  bool verbose = false;                    ///< progress on stderr
  /// Stage progress for progress bars: (stage, 0) when it starts, fractions in between
  /// (solve), (stage, 1) when it ends. Stages: read, mesh, setup, solve, warp, write, report.
  std::function<void(const std::string& stage, double fraction)> progress;
};

/// What a registration did.
struct RegistrationOutcome {
  SolveReport solve;                       ///< the solver's report
  RegistrationReport report;               ///< the report written (empty structures if the solve failed)
  std::vector<std::filesystem::path> written;  ///< files written into the output directory
};

/// The pipeline's solver kind of a registration solver (runSolver).
SolverKind solverKind(RegistrationSolver solver);

/// The material of meshed label `l` of role `role`: its `materials` entry, else its role's
/// (RegistrationOptions::materials).
Material labelMaterial(const RegistrationOptions& o, Label l, LabelRole role);

/// Runs the whole job into `outDir` (created if missing). Outputs are staged in a hidden
/// temporary directory and moved into `outDir` only when everything succeeded, so a failure
/// leaves no partial set. When the solve does not converge only `solve.json` is written and
/// the outcome carries the status. Throws InputError naming the file or option on bad input.
///
/// Outputs: warped_t1.nrrd, warped_labels.nrrd, warped_labels.seg.nrrd, displacement_field.h5
/// and .nrrd (resampling convention, output grid: x + d(x) is the preop point; for images),
/// displacement_field_modeling.h5 and .nrrd (modelling convention, preop grid: X + d(X) is
/// where preop point X went; for points, models, tracts), mesh_preop.vtu and
/// mesh_intraop.vtu (point data displacement), report.{json,md}, report_*.tsv + .schema.tsv,
/// cog_*.mrk.json, figure_{axial,coronal,displacement}.png, solve.json.
RegistrationOutcome runRegistration(const RegistrationInputs& inputs, const RegistrationOptions& options,
                                    const std::filesystem::path& outDir);

}  // namespace brainshift
