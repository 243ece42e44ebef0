#include "pipeline/register_summary.h"

#include <cstdio>

#include "materials/bimodular.h"
#include "materials/ogden.h"

namespace brainshift {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// Material with its moduli, for the report.
std::string describe(const Material& m) {
  char b[128];
  if (const auto* bm = std::get_if<Bimodular>(&m))
    std::snprintf(b, sizeof b, "bi-modular, mu %.0f/%.0f Pa (compression/extension)", bm->muCompression,
                  bm->muExtension);
  else if (const auto* nh = std::get_if<NeoHookean>(&m))
    std::snprintf(b, sizeof b, "neo-Hookean, mu %.1f Pa, kappa %.1f Pa", nh->mu, nh->kappa);
  else if (const auto* og = std::get_if<Ogden>(&m))
    std::snprintf(b, sizeof b, "Ogden, mu %.0f Pa, alpha %g%s, kappa %.0f Pa", og->shearModulus(), og->terms[0].alpha,
                  og->terms.size() > 1 ? " (first of several terms)" : "", og->kappa);
  else
    std::snprintf(b, sizeof b, "%s", materialName(m).c_str());
  return b;
}

nlohmann::json solveJson(const SolveReport& s, const EvidenceLoads& loads, const std::vector<std::string>& conditions,
                         int nodes, int tets, const RegistrationOptions& o) {
  nlohmann::json phases = nlohmann::json::object();
  for (const auto& p : s.timings) phases[p.name] = p.seconds;
  nlohmann::json j = {{"status", toString(s.status)},     {"converged", s.converged()},
                      {"message", s.message},
                      {"solver", toString(solverKind(o.solver))},
                      {"element", elementName(o.element)}, {"iterations", s.iterations},
                      {"error_estimate_mm", s.errorEstimate}, {"residual_uN", s.residual},
                      {"min_J", s.minJ},                  {"nodes", nodes},
                      {"tets", tets},                     {"evidence", loads.summary},
                      {"boundary_conditions", conditions}, {"solver_phases_s", phases}};
  if (s.invertedElement >= 0)
    j["inverted_element"] = {{"id", s.invertedElement},
                             {"reference_centroid_lps_mm",
                              {s.invertedPosition[0], s.invertedPosition[1], s.invertedPosition[2]}}};
  return j;
}

std::string fixedEndName(const LabelPlan& plan) {
  if (plan.fixed.empty()) return "the mesh (no fixed-end label)";
  std::string s;
  for (Label l : plan.fixed) s += (s.empty() ? "" : ", ") + plan.names.at(l) + " (label " + std::to_string(l) + ")";
  return s;
}

std::string modelledSummary(const RegistrationOptions& opt, const LabelPlan& plan, const std::set<Label>& voids,
                            int tets, const std::vector<RefinementBall>& refine, const std::set<int>& meshLabels,
                            int iterations) {
  std::string m = std::to_string(tets) + " " + elementName(opt.element) + " tets (" + num(opt.meshSizeMm) + " mm";
  for (const auto& [l, sz] : opt.labelSizeMm) m += ", label " + std::to_string(l) + " " + num(sz) + " mm";
  for (const auto& b : refine)
    m += ", " + num(b.sizeMm) + " mm within " + num(b.radiusMm) + " mm of (" + num(b.centreMm.x()) + ", " +
         num(b.centreMm.y()) + ", " + num(b.centreMm.z()) + ")";
  m += ") of labels";
  for (int l : meshLabels)
    if (!voids.count(static_cast<Label>(l))) m += " " + std::to_string(l);
  m += " (roles from " + plan.source + "), " + describe(opt.parenchyma);
  for (int l : meshLabels) {
    const Label L = static_cast<Label>(l);
    if (voids.count(L)) continue;
    const LabelRole role = plan.roleOf(L);
    const Material mat = labelMaterial(opt, L, role);
    if (opt.materials.count(L) || (role == LabelRole::Ventricles && opt.ventricleMaterial))
      m += "; label " + std::to_string(l) + " " + plan.names.at(L) + ": " + describe(mat);
    else if (const double k = opt.relativeStiffness.count(L) ? opt.relativeStiffness.at(L)
                              : role == LabelRole::Tumour  ? opt.tumourStiffness
                                                           : 1.0;
             k != 1.0)
      m += "; label " + std::to_string(l) + " " + plan.names.at(L) + ": " + num(k) + "x stiffer, " + describe(mat);
  }
  for (Label l : voids) m += "; label " + std::to_string(l) + " " + plan.names.at(l) + ": void";
  m += std::string(opt.skullContact ? (opt.skullSurface == SkullSurface::Smoothed ? ", frictionless contact with the smoothed skull"
                                                                                   : ", frictionless skull contact")
                                    : "") +
       (opt.fixedInferiorMm <= 0 ? std::string() : ", inferior end of " + fixedEndName(plan) + " fixed") +
       (opt.solver == RegistrationSolver::Newton
            ? "; Newton (" + std::to_string(iterations) + " iterations)"
            : "; dynamic relaxation to " + num(opt.toleranceMm) + " mm (" + std::to_string(iterations) + " steps)");
  return m;
}

}  // namespace brainshift
