// `brainshift register`: the whole job — mesh, loads from intraop evidence, solve, warp,
// report — from a registration scene (docs/register.md) or from flags for the common case.
#include <cstdio>
#include <iostream>
#include <algorithm>
#include <cstdlib>
#include <memory>
#include <optional>

#include "commands.h"
#include "progress_bar.h"
#include "materials/bimodular.h"
#include "materials/neo_hookean.h"
#include "pipeline/register_job.h"
#include "pipeline/registration_scene.h"

namespace brainshift::cli {

// Slicer CLI-module description of `register` (Slicer runs `<exe> --xml`, then the
// executable with these flags; see README "Use from 3D Slicer").
const char* registerXml() {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<executable>
  <category>Registration.Biomechanical</category>
  <title>brainshift register</title>
  <description>Biomechanical brain-shift registration: warps the preop MRI and its labels into the intraop configuration from intraoperative evidence of the brain surface (finite-deformation FE model, skull contact). Writes warped images, a displacement field transform and a centre-of-gravity report.</description>
  <version>0.2.0</version>
  <documentation-url>https://example.invalid/brainshift/README.md</documentation-url>
  <license>see repository</license>
  <contributor>brainshift developers</contributor>
  <parameters>
    <label>Inputs</label>
    <description>Preop image and segmentation, and the intraop evidence.</description>
    <image>
      <name>preop</name><longflag>preop</longflag><label>Preop T1</label>
      <description>Preoperative MRI.</description><channel>input</channel>
    </image>
    <image type="label">
      <name>labels</name><longflag>labels</longflag><label>Preop labelmap</label>
      <description>Preop segmentation: a labelmap (1 parenchyma, 2 ventricles, 3 tumour, 4 brainstem unless a label table says otherwise) or a .seg.nrrd whose segment names give the roles.</description><channel>input</channel>
    </image>
    <geometry>
      <name>intraopSurface</name><longflag>intraop-surface</longflag><label>Exposed cortex surface</label>
      <description>Intraop surface of the exposed cortex (LPS unless the file says RAS).</description><channel>input</channel>
    </geometry>
    <image type="label">
      <name>intraopLabels</name><longflag>intraop-labels</longflag><label>Intraop labelmap</label>
      <description>Observed intraop segmentation (for the report; defines the output grid).</description><channel>input</channel>
    </image>
    <pointfile fileExtensions=".mrk.json,.fcsv">
      <name>preopLandmarks</name><longflag>preop-landmarks</longflag><label>Preop landmarks</label>
      <description>Landmarks in the preop image.</description><channel>input</channel>
    </pointfile>
    <pointfile fileExtensions=".mrk.json,.fcsv">
      <name>intraopLandmarks</name><longflag>intraop-landmarks</longflag><label>Intraop landmarks</label>
      <description>The same landmarks intraoperatively.</description><channel>input</channel>
    </pointfile>
  </parameters>
  <parameters>
    <label>Model</label>
    <description>Registration model.</description>
    <double>
      <name>meshSize</name><longflag>mesh-size-mm</longflag><label>Mesh size (mm)</label>
      <description>Tetrahedral mesh cell size.</description><default>5</default>
    </double>
    <double>
      <name>tolerance</name><longflag>tolerance-mm</longflag><label>Solver tolerance (mm)</label>
      <description>Bound on the displacement error of dynamic relaxation.</description><default>0.01</default>
    </double>
  </parameters>
  <parameters>
    <label>Outputs</label>
    <description>Output directory.</description>
    <directory>
      <name>out</name><longflag>out</longflag><label>Output directory</label>
      <description>warped_t1.nrrd, warped_labels.seg.nrrd, displacement_field.h5, report.md, ...</description><channel>output</channel>
    </directory>
  </parameters>
</executable>
)";
}

namespace {

// A label list flag: "none" (an empty list), or comma-separated values 1..65535; nothing when
// the flag was not given.
std::optional<std::vector<Label>> parseLabelList(const std::string& text, const char* flag) {
  if (text.empty()) return std::nullopt;
  std::vector<Label> v;
  if (text == "none") return v;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    char* end = nullptr;
    const long l = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || l < 1 || l > 65535)
      throw CLI::ValidationError(flag, "'" + item + "' is not a label value 1..65535 (a list is comma separated, or 'none')");
    v.push_back(static_cast<Label>(l));
    at = comma + 1;
  }
  return v;
}

}  // namespace

void addRegisterCommand(CLI::App& app) {
  struct Args {
    std::string scene, out;
    RegistrationInputs in;
    RegistrationOptions o;
    std::string interpolation = "linear", element = "averaged-pressure", solver = "dynamic-relaxation",
                parenchyma = "ogden", skullSurface = "faceted";
    std::vector<int> voidLabels;
    std::string brainLabels, tumourLabels, ventricleLabels, fixedLabels;
    std::vector<std::string> labelSizes;
    bool quiet = false, verbose = false, noFigures = false, noContact = false, xml = false, labelsAsEvidence = false,
         voidVentricles = false;
    double tumourStiffness = 3, ventricleE = 100;  // the library defaults (RegistrationOptions::tumourStiffness, ::ventricleMaterial)
    CLI::Option *tumourGiven = nullptr, *ventricleGiven = nullptr, *toleranceGiven = nullptr;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("register", "Brain-shift registration: mesh → loads from intraop evidence → solve → warp → report");
  c->add_flag("--xml", a->xml, "print the Slicer CLI-module description and exit");
  c->add_option("--scene", a->scene, "registration scene (JSON, docs/register.md); flags below override nothing")->check(CLI::ExistingFile);
  c->add_option("--out", a->out, "output directory");
  c->add_option("--preop", a->in.preopImage, "preop T1 image")->check(CLI::ExistingFile);
  c->add_option("--labels", a->in.preopLabels, "preop labelmap")->check(CLI::ExistingFile);
  c->add_option("--intraop-surface", a->in.evidence.surface, "exposed-cortex surface (.vtp/.vtk/.stl)")->check(CLI::ExistingFile);
  c->add_option("--intraop-labels", a->in.intraopLabels, "observed intraop labelmap (report, output grid)")->check(CLI::ExistingFile);
  c->add_flag("--labels-as-evidence", a->labelsAsEvidence, "drive the model with the --intraop-labels brain outline too (where it left the preop outline)");
  c->add_option("--intraop-image", a->in.intraopImage, "intraop image (output grid, figures)")->check(CLI::ExistingFile);
  c->add_option("--preop-landmarks", a->in.evidence.preopLandmarks, "preop landmarks (.mrk.json/.fcsv)")->check(CLI::ExistingFile);
  c->add_option("--intraop-landmarks", a->in.evidence.intraopLandmarks, "intraop landmarks (.mrk.json/.fcsv)")->check(CLI::ExistingFile);
  c->add_option("--node-displacements", a->in.evidence.nodeDisplacements, "`id ux uy uz` file for mesh nodes")->check(CLI::ExistingFile);
  c->add_option("--mesh-size-mm", a->o.meshSizeMm, "mesh cell size, mm")->check(CLI::PositiveNumber)->capture_default_str();
  a->toleranceGiven = c->add_option("--tolerance-mm", a->o.toleranceMm, "DR displacement error bound, mm")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--evidence-smoothing-mm", a->o.evidence.smoothingMm, "σ of the moving-least-squares smoothing of surface/labelmap displacements over the driven nodes, mm (0: none)")->check(CLI::NonNegativeNumber)->capture_default_str();
  c->add_option("--interpolation", a->interpolation, "T1 resampling: linear | bspline")->check(CLI::IsMember({"linear", "bspline"}))->capture_default_str();
  c->add_flag("--no-contact", a->noContact, "no skull contact (undriven surface nodes free)");
  c->add_option("--skull-surface", a->skullSurface, "skull contact surface: faceted (preop outline) | smoothed (B-spline of its distance; needed by --solver newton)")->check(CLI::IsMember({"faceted", "smoothed"}))->capture_default_str();
  c->add_option("--skull-spacing-mm", a->o.skullSpacingMm, "smoothed skull: B-spline grid spacing, mm")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--fixed-inferior-mm", a->o.fixedInferiorMm, "fix the brainstem's exterior nodes this far above its lowest point, mm (0: none)")->check(CLI::NonNegativeNumber)->capture_default_str();
  a->tumourGiven = c->add_option("--tumour-stiffness", a->tumourStiffness, "tumour: the parenchyma's material with every modulus × this")->check(CLI::PositiveNumber)->capture_default_str();
  a->ventricleGiven = c->add_option("--ventricle-e", a->ventricleE, "ventricles: compressible neo-Hookean with this E, Pa (ν 0.1); 0: the parenchyma's material")->check(CLI::NonNegativeNumber)->capture_default_str();
  c->add_option("--element", a->element, "element: averaged-pressure | linear | quadratic")->check(CLI::IsMember({"averaged-pressure", "linear", "quadratic"}))->capture_default_str();
  c->add_option("--solver", a->solver, "solver: dynamic-relaxation | newton")->check(CLI::IsMember({"dynamic-relaxation", "newton"}))->capture_default_str();
  c->add_option("--parenchyma", a->parenchyma, "parenchyma material: ogden (E 1200 Pa, alpha -4.7) | bimodular (E 1800/900 Pa) | neo-hookean (E 3000 Pa); nu 0.49")->check(CLI::IsMember({"bimodular", "neo-hookean", "ogden"}))->capture_default_str();
  c->add_option("--label-table", a->o.labelRoles.table, "names of the label values: brainshift (1 parenchyma, 2 ventricles, 3 tumour, 4 brainstem) | freesurfer (aseg, aparc+aseg, SynthSeg) | a colour table file (.ctbl, FreeSurfer LUT); default: a .seg.nrrd's segment names, else brainshift");
  c->add_option("--brain-labels", a->brainLabels, "labels of the parenchyma, comma separated (replaces what the names say)");
  c->add_option("--tumour-labels", a->tumourLabels, "labels of the tumour, comma separated, or none");
  c->add_option("--ventricle-labels", a->ventricleLabels, "labels of the ventricles, comma separated, or none");
  c->add_option("--fixed-labels", a->fixedLabels, "labels whose inferior end is fixed (brainstem), comma separated, or none");
  c->add_flag("--void-ventricles", a->voidVentricles, "ventricles meshed but left out of the mechanics (their walls move freely)");
  c->add_option("--void-labels", a->voidLabels, "labels meshed but left out of the mechanics (fluid cavities), e.g. 2");
  c->add_option("--label-size", a->labelSizes, "per-label mesh size LABEL:MM, repeatable (e.g. --label-size 3:2.5 refines the tumour)");
  c->add_option("--max-tets", a->o.maxPredictedTets, "refuse meshing above this predicted tet count (memory, time)")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--refine-evidence-mm", a->o.evidenceRefineMm, "mesh this fine within 15 mm of the evidence, mm (0: off)")->check(CLI::NonNegativeNumber)->capture_default_str();
  c->add_flag("--no-figures", a->noFigures, "skip the PNG figures");
  c->add_flag("--quiet", a->quiet, "no progress on stderr");
  c->add_flag("--verbose", a->verbose, "stage lines and the solver's steps/iterations on stderr instead of progress bars");
  c->callback([a] {
    if (a->xml) {
      std::cout << registerXml();
      return;
    }
    if (a->out.empty()) throw CLI::RequiredError("--out");
    RegistrationInputs in = a->in;
    RegistrationOptions o = a->o;
    if (!a->scene.empty()) {
      const RegistrationScene s = readRegistrationScene(a->scene);
      in = s.inputs;
      o = s.options;
    } else {
      if (a->solver == "newton" && a->toleranceGiven->count())
        throw CLI::ValidationError("--tolerance-mm", "is dynamic relaxation's error bound, not used by Newton (which iterates to its own residual tolerance)");
      if (in.preopImage.empty()) throw CLI::RequiredError("--preop");
      if (in.preopLabels.empty()) throw CLI::RequiredError("--labels");
      if (a->labelsAsEvidence) {
        if (in.intraopLabels.empty()) throw CLI::ValidationError("--labels-as-evidence", "needs --intraop-labels");
        in.evidence.brainLabelmap = in.intraopLabels;
      }
      if (in.evidence.empty())
        throw CLI::ValidationError("evidence", "give --intraop-surface, --preop-landmarks/--intraop-landmarks, --node-displacements or --intraop-labels with --labels-as-evidence");
      o.interpolation = a->interpolation == "bspline" ? Interpolation::BSpline : Interpolation::Linear;
      o.skullContact = !a->noContact;
      o.skullSurface = a->skullSurface == "smoothed" ? SkullSurface::Smoothed : SkullSurface::Faceted;
      o.figures = !a->noFigures;
      o.element = a->element == "linear"      ? TetFormulation::Linear
                  : a->element == "quadratic" ? TetFormulation::Quadratic
                                              : TetFormulation::NodalAveragedPressure;
      if (a->parenchyma == "neo-hookean") o.parenchyma = NeoHookean::fromYoungPoisson(3000.0, 0.49);
      if (a->parenchyma == "bimodular") o.parenchyma = Bimodular::fromYoungPoisson(1800.0, 900.0, 0.49);
      o.solver = a->solver == "newton" ? RegistrationSolver::Newton : RegistrationSolver::DynamicRelaxation;
      o.labelSizeMm = parseLabelSizes(a->labelSizes);
      for (int l : a->voidLabels) {
        if (l <= 0 || l > 65535) throw CLI::ValidationError("--void-labels", "label values are 1..65535");
        o.voidLabels.insert(static_cast<Label>(l));
      }
      o.voidVentricles = a->voidVentricles;
      o.labelRoles.brain = parseLabelList(a->brainLabels, "--brain-labels");
      o.labelRoles.tumour = parseLabelList(a->tumourLabels, "--tumour-labels");
      o.labelRoles.ventricles = parseLabelList(a->ventricleLabels, "--ventricle-labels");
      o.labelRoles.fixed = parseLabelList(a->fixedLabels, "--fixed-labels");
      // Only flags actually given replace the library's default materials.
      if (a->tumourGiven->count()) o.tumourStiffness = a->tumourStiffness;
      if (a->ventricleGiven->count()) {
        if (a->ventricleE > 0) o.ventricleMaterial = NeoHookean::fromYoungPoisson(a->ventricleE, 0.1);
        else o.ventricleMaterial.reset();
      }
    }
    // Progress bars instead of the library's stage lines; details stay in the report.
    auto bar = std::make_shared<ProgressBar>();
    if (!a->quiet && !a->verbose) o.progress = [bar](const std::string& stage, double f) { bar->update(stage, f); };
    o.verbose = a->verbose;
    const RegistrationOutcome r = runRegistration(in, o, a->out);
    if (!a->quiet) std::fprintf(stderr, "[register] %s\n", r.solve.message.c_str());
    if (!r.solve.converged()) throw NumericalFailure("registration solve did not converge: " + r.solve.message);
    // The centre-of-gravity table (LPS mm), as in the report.
    std::printf("%-12s %26s %26s %26s\n", "structure", "preop COG (LPS mm)", "predicted shift (mm)",
                "shift error (mm)");
    for (const auto& s : r.report.structures) {
      std::printf("%-12s %8.2f %8.2f %8.2f %8.2f %8.2f %8.2f", s.name.c_str(), s.preopCog.x(), s.preopCog.y(),
                  s.preopCog.z(), s.predictedShift.x(), s.predictedShift.y(), s.predictedShift.z());
      if (s.shiftError) std::printf(" %8.2f %8.2f %8.2f", s.shiftError->x(), s.shiftError->y(), s.shiftError->z());
      std::printf("\n");
    }
    double total = 0;
    for (const auto& t : r.report.timings) {
      std::printf("  %-8s %7.2f s\n", t.name.c_str(), t.seconds);
      total += t.seconds;
    }
    std::printf("  %-8s %7.2f s\n", "total", total);
    for (const auto& f : r.written) std::cout << "wrote " << f.string() << "\n";
  });
}

}  // namespace brainshift::cli
