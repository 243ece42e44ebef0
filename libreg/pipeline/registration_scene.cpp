#include "pipeline/registration_scene.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "pipeline/json_reader.h"
#include "pipeline/scene_parts.h"

namespace brainshift {

namespace fs = std::filesystem;

namespace {

// model.label_roles: {"table": NAME or FILE, "brain": [..] | "none", "tumour", "ventricles",
// "fixed"}; a table file relative to the scene.
LabelRoleOptions parseLabelRoles(const nlohmann::json& j, const std::string& where, const fs::path& base) {
  JsonObject r(j, where);
  LabelRoleOptions o;
  o.names = {r.path("table"), r.path("brain"), r.path("tumour"), r.path("ventricles"), r.path("fixed")};
  if (r.has("table")) {
    o.table = r.string("table");
    if (builtinLabelTable(o.table).empty() && fs::path(o.table).is_relative()) o.table = (base / o.table).string();
  }
  auto list = [&](const char* key, std::optional<std::vector<Label>>& out) {
    if (!r.has(key)) return;
    out.emplace();
    if (r.value(key) == "none") return;
    for (int l : r.integers(key)) {
      if (l <= 0 || l > 65535) r.fail(key, "label values are 1..65535 (or \"none\")");
      out->push_back(static_cast<Label>(l));
    }
  };
  list("brain", o.brain);
  list("tumour", o.tumour);
  list("ventricles", o.ventricles);
  list("fixed", o.fixed);
  r.done();
  return o;
}

}  // namespace

RegistrationScene readRegistrationScene(const fs::path& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path.string() + ": cannot open the registration scene");
  std::stringstream ss;
  ss << f.rdbuf();
  const nlohmann::json j = parseJsonFile(ss.str(), path.string());
  const fs::path base = path.parent_path();
  RegistrationScene s;
  JsonObject top(j, path.string());
  auto file = [&](JsonObject& o, const std::string& key, bool required) -> fs::path {
    if (!required && !o.has(key)) return {};
    fs::path p = o.string(key);
    if (p.is_relative()) p = base / p;
    if (const std::string why = inputFileProblem(p); !why.empty()) o.fail(key, why);
    return p;
  };
  {
    JsonObject preop(top.value("preop"), top.path("preop"));
    s.inputs.preopImage = file(preop, "image", true);
    s.inputs.preopLabels = file(preop, "labels", true);
    preop.done();
  }
  {
    JsonObject in(top.value("intraop"), top.path("intraop"));
    s.inputs.evidence.surface = file(in, "surface", false);
    s.inputs.evidence.nodeDisplacements = file(in, "node_displacements", false);
    s.inputs.intraopLabels = file(in, "labels", false);
    s.inputs.intraopImage = file(in, "image", false);
    if (in.has("landmarks")) {
      JsonObject lm(in.value("landmarks"), in.path("landmarks"));
      s.inputs.evidence.preopLandmarks = file(lm, "preop", true);
      s.inputs.evidence.intraopLandmarks = file(lm, "intraop", true);
      lm.done();
    }
    if (in.boolean("labels_as_evidence", false)) {
      if (s.inputs.intraopLabels.empty()) in.fail("labels_as_evidence", "needs 'labels'");
      s.inputs.evidence.brainLabelmap = s.inputs.intraopLabels;
    }
    if (s.inputs.evidence.empty())
      in.fail("surface", "no evidence: give 'surface', 'landmarks', 'node_displacements' or 'labels' with 'labels_as_evidence'");
    in.done();
  }
  RegistrationOptions& o = s.options;
  if (top.has("model")) {
    JsonObject m(top.value("model"), top.path("model"));
    o.meshSizeMm = m.number("mesh_size_mm", o.meshSizeMm);
    if (!(o.meshSizeMm > 0)) m.fail("mesh_size_mm", "must be > 0");
    for (const char* old : {"labels", "fixed_label"})
      if (m.has(old))
        m.fail(old, "label numbers are given by role now: model.label_roles {\"table\", \"brain\", \"tumour\", "
                    "\"ventricles\", \"fixed\"} (docs/register.md, \"Label roles\")");
    if (m.has("label_roles")) o.labelRoles = parseLabelRoles(m.value("label_roles"), m.path("label_roles"), base);
    o.fixedInferiorMm = m.number("fixed_inferior_mm", o.fixedInferiorMm);
    if (!(o.fixedInferiorMm >= 0)) m.fail("fixed_inferior_mm", "must be ≥ 0 (0: nothing fixed)");
    o.skullContact = m.boolean("skull_contact", o.skullContact);
    const std::string skullSurface = m.string("skull_surface", "faceted");
    if (skullSurface == "faceted") o.skullSurface = SkullSurface::Faceted;
    else if (skullSurface == "smoothed") o.skullSurface = SkullSurface::Smoothed;
    else m.fail("skull_surface", "'faceted' or 'smoothed', not '" + skullSurface + "'");
    o.skullSpacingMm = m.number("skull_spacing_mm", o.skullSpacingMm);
    if (!(o.skullSpacingMm > 0)) m.fail("skull_spacing_mm", "must be > 0");
    o.toleranceMm = m.number("tolerance_mm", o.toleranceMm);
    if (!(o.toleranceMm > 0)) m.fail("tolerance_mm", "must be > 0");
    o.evidence.maxProjectionMm = m.number("max_projection_mm", o.evidence.maxProjectionMm);
    if (!(o.evidence.maxProjectionMm > 0)) m.fail("max_projection_mm", "must be > 0");
    o.evidence.maxGrazingDeg = m.number("max_grazing_deg", o.evidence.maxGrazingDeg);
    if (!(o.evidence.maxGrazingDeg > 0 && o.evidence.maxGrazingDeg <= 90)) m.fail("max_grazing_deg", "must be in (0, 90]");
    o.evidence.smoothingMm = m.number("evidence_smoothing_mm", o.evidence.smoothingMm);
    if (!(o.evidence.smoothingMm >= 0)) m.fail("evidence_smoothing_mm", "must be ≥ 0 (0: no smoothing)");
    o.labelSizeMm = parseLabelSizes(m, "label_size_mm");
    o.refine = parseRefinement(m, "refine");
    o.maxPredictedTets = m.number("max_tets", o.maxPredictedTets);
    if (!(o.maxPredictedTets >= 1)) m.fail("max_tets", "must be ≥ 1");
    o.evidenceRefineMm = m.number("refine_evidence_mm", 0.0);
    if (!(o.evidenceRefineMm >= 0)) m.fail("refine_evidence_mm", "must be ≥ 0 (0: no refinement)");
    const std::string element = m.string("element", "averaged-pressure");
    if (element == "averaged-pressure") o.element = TetFormulation::NodalAveragedPressure;
    else if (element == "linear") o.element = TetFormulation::Linear;
    else if (element == "quadratic") o.element = TetFormulation::Quadratic;
    else m.fail("element", "'averaged-pressure', 'linear' or 'quadratic', not '" + element + "'");
    const std::string solver = m.string("solver", "dynamic-relaxation");
    if (solver == "dynamic-relaxation") o.solver = RegistrationSolver::DynamicRelaxation;
    else if (solver == "newton") o.solver = RegistrationSolver::Newton;
    else m.fail("solver", "'dynamic-relaxation' or 'newton', not '" + solver + "'");
    if (o.solver == RegistrationSolver::Newton && m.has("tolerance_mm"))
      m.fail("tolerance_mm", "is dynamic relaxation's error bound, not used by Newton (which iterates to its own residual tolerance): drop it");
    if (m.has("materials")) {
      // Replaces the default per-label materials; unlisted labels get the parenchyma's (times
      // relative_stiffness).
      const auto& mats = m.value("materials");
      if (!mats.is_array()) m.fail("materials", "expected an array");
      o.materials.clear();
      for (std::size_t i = 0; i < mats.size(); ++i) {
        const std::string where = m.path("materials") + "[" + std::to_string(i) + "]";
        const SceneMaterial sm = parseSceneMaterial(mats[i], where);
        for (int l : sm.labels) {
          if (l <= 0 || l > 65535) throw InputError(where + ".labels: label values are 1..65535");
          if (!o.materials.emplace(static_cast<Label>(l), sm.material).second)
            throw InputError(where + ".labels: label " + std::to_string(l) + " already has a material");
        }
      }
    }
    if (m.has("relative_stiffness")) {
      // Replaces the tumour's factor for the labels listed; a label with its own material
      // would ignore it.
      o.relativeStiffness = parseLabelSizes(m, "relative_stiffness", "stiffness factor");
      for (const auto& [l, k] : o.relativeStiffness)
        if (o.materials.count(l))
          m.fail("relative_stiffness." + std::to_string(l),
                 "label " + std::to_string(l) + " has its own material (model.materials)");
    }
    o.tumourStiffness = m.number("tumour_stiffness", o.tumourStiffness);
    if (!(o.tumourStiffness > 0)) m.fail("tumour_stiffness", "must be > 0");
    if (m.has("ventricle_material")) {
      nlohmann::json vj = m.value("ventricle_material");
      if (vj == "parenchyma") {
        o.ventricleMaterial.reset();
      } else {
        if (!vj.is_object()) m.fail("ventricle_material", "expected a material object or \"parenchyma\"");
        if (vj.contains("labels")) m.fail("ventricle_material", "takes no 'labels' (it applies to every ventricle label)");
        vj["labels"] = {0};
        o.ventricleMaterial = parseSceneMaterial(vj, m.path("ventricle_material")).material;
      }
    }
    o.voidVentricles = m.boolean("void_ventricles", o.voidVentricles);
    if (m.has("parenchyma")) {
      nlohmann::json pj = m.value("parenchyma");
      if (!pj.is_object()) m.fail("parenchyma", "expected a material object");
      if (pj.contains("labels")) m.fail("parenchyma", "takes no 'labels' (it applies, times relative_stiffness, to every label without a material)");
      pj["labels"] = {0};
      o.parenchyma = parseSceneMaterial(pj, m.path("parenchyma")).material;
    }
    if (m.has("void_labels")) {
      o.voidLabels.clear();
      for (int l : m.integers("void_labels")) {
        if (l <= 0 || l > 65535) m.fail("void_labels", "label values are 1..65535");
        o.voidLabels.insert(static_cast<Label>(l));
      }
    }
    m.done();
  }
  if (top.has("warp")) {
    JsonObject w(top.value("warp"), top.path("warp"));
    const std::string interp = w.string("interpolation", "linear");
    if (interp == "linear") o.interpolation = Interpolation::Linear;
    else if (interp == "bspline") o.interpolation = Interpolation::BSpline;
    else w.fail("interpolation", "'linear' or 'bspline', not '" + interp + "'");
    w.done();
  }
  if (top.has("report")) {
    JsonObject r(top.value("report"), top.path("report"));
    o.figures = r.boolean("figures", o.figures);
    if (r.has("figure_label")) {
      const int figureLabel = r.integer("figure_label", 0);
      if (figureLabel <= 0 || figureLabel > 65535) r.fail("figure_label", "label values are 1..65535");
      o.figureLabel = static_cast<Label>(figureLabel);
    }
    r.done();
  }
  top.done();
  return s;
}

}  // namespace brainshift
