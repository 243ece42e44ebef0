#include "report/report_tables.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/atomic_write.h"
#include "core/error.h"
#include "report/markups_io.h"

namespace brainshift {
namespace {

using Vec = Eigen::Vector3d;

TableColumn num(const std::string& name, const std::string& longName, const std::string& unit = "mm") {
  return {name, "double", longName, longName, unit};
}

// Three LPS columns, three RAS columns and the magnitude of an optional vector.
void addVectorColumns(std::vector<TableColumn>& cols, const std::string& prefix, const std::string& what) {
  for (const char* a : {"L", "P", "S"})
    cols.push_back(num(prefix + "_" + a, what + ", LPS " + a + " component"));
  for (const char* a : {"R", "A", "S"})
    cols.push_back(num(prefix + "_ras_" + a, what + ", RAS " + a + " component"));
  cols.push_back(num(prefix + "_mm", "|" + what + "|"));
}

void addVectorCells(std::vector<std::string>& row, const std::optional<Vec>& v) {
  if (!v) {
    row.insert(row.end(), 7, "");
    return;
  }
  const Vec r = lpsToRas(*v);
  for (int a = 0; a < 3; ++a) row.push_back(formatCell((*v)[a]));
  for (int a = 0; a < 3; ++a) row.push_back(formatCell(r[a]));
  row.push_back(formatCell(v->norm()));
}

std::string cell(const std::optional<double>& v) { return v ? formatCell(*v) : ""; }

nlohmann::json vec(const Vec& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json vec(const std::optional<Vec>& v) { return v ? vec(*v) : nlohmann::json(nullptr); }
nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

void writeText(const std::filesystem::path& path, const std::string& text) {
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << text;
    if (!out) throw OutputError("cannot write " + path.string());
  });
}

std::string fixed(double v, int decimals = 2) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0;  // no "-0.00"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string triple(const Vec& v, int decimals = 2) {
  return "(" + fixed(v.x(), decimals) + ", " + fixed(v.y(), decimals) + ", " + fixed(v.z(), decimals) + ")";
}

}  // namespace

Table structureTable(const RegistrationReport& report) {
  Table t;
  t.columns = {{"structure", "string", "Structure", "Structure name", ""},
               {"label", "int", "Label value", "Label value in the labelmaps", ""},
               num("preop_volume_mm3", "Preop volume", "mm3")};
  for (const char* a : {"L", "P", "S"})
    t.columns.push_back(num(std::string("preop_cog_") + a, std::string("Preop centre of gravity, LPS ") + a));
  addVectorColumns(t.columns, "predicted_shift", "Predicted COG displacement");
  addVectorColumns(t.columns, "observed_shift", "Observed COG displacement");
  addVectorColumns(t.columns, "shift_error", "Predicted minus observed COG displacement");
  t.columns.push_back(num("dice", "Dice coefficient of warped preop vs intraop label", ""));
  t.columns.push_back(num("hausdorff95_mm", "95% Hausdorff distance"));
  t.columns.push_back(num("hausdorff_max_mm", "Maximum Hausdorff distance"));
  for (const auto& s : report.structures) {
    std::vector<std::string> row{s.name, std::to_string(s.label), formatCell(s.preopVolumeMm3)};
    for (int a = 0; a < 3; ++a) row.push_back(formatCell(s.preopCog[a]));
    addVectorCells(row, s.predictedShift);
    addVectorCells(row, s.observedShift);
    addVectorCells(row, s.shiftError);
    row.push_back(cell(s.dice));
    row.push_back(cell(s.hausdorff95Mm));
    row.push_back(cell(s.hausdorffMaxMm));
    t.rows.push_back(std::move(row));
  }
  return t;
}

Table landmarkTable(const RegistrationReport& report) {
  Table t;
  t.columns = {{"landmark", "string", "Landmark", "Landmark label", ""}};
  for (const char* what : {"preop", "observed", "predicted"})
    for (const char* a : {"L", "P", "S"})
      t.columns.push_back(num(std::string(what) + "_" + a, std::string(what) + " position, LPS " + a));
  t.columns.push_back(num("shift_mm", "Observed minus preop distance (error without registration)"));
  t.columns.push_back(num("tre_mm", "Target registration error |predicted - observed|"));
  t.columns.push_back({"converged", "bit", "Converged", "Field inversion converged", ""});
  for (const auto& l : report.landmarks) {
    std::vector<std::string> row{l.label};
    for (const Vec* v : {&l.preop, &l.observed, &l.predicted})
      for (int a = 0; a < 3; ++a) row.push_back(formatCell((*v)[a]));
    row.push_back(formatCell(l.shiftMm));
    row.push_back(formatCell(l.treMm));
    row.push_back(l.converged ? "1" : "0");
    t.rows.push_back(std::move(row));
  }
  return t;
}

Table timingTable(const RegistrationReport& report) {
  Table t;
  t.columns = {{"stage", "string", "Stage", "Pipeline stage", ""}, num("seconds", "Wall time", "s")};
  double total = 0;
  for (const auto& s : report.timings) {
    t.rows.push_back({s.name, formatCell(s.seconds)});
    total += s.seconds;
  }
  t.rows.push_back({"total", formatCell(total)});
  return t;
}

void writeReportJson(const RegistrationReport& report, const std::filesystem::path& path) {
  nlohmann::json j;
  j["case"] = report.caseName;
  j["coordinate_system"] = "LPS";
  j["units"] = {{"length", "mm"}, {"time", "s"}};
  j["evidence"] = {{"description", report.evidence}, {"driven_nodes", report.drivenNodes}};
  j["modelled"] = report.modelled;
  j["notes"] = report.notes;
  j["displacement"] = {{"max_mm", report.maxDisplacementMm},
                       {"mean_mm", report.meanDisplacementMm},
                       {"min_jacobian", report.minJacobian}};
  auto& structures = j["structures"] = nlohmann::json::array();
  for (const auto& s : report.structures) {
    structures.push_back({{"name", s.name},
                          {"label", s.label},
                          {"preop_volume_mm3", s.preopVolumeMm3},
                          {"preop_cog", vec(s.preopCog)},
                          {"predicted_cog", vec(s.predictedCog)},
                          {"predicted_shift", vec(s.predictedShift)},
                          {"predicted_shift_ras", vec(lpsToRas(s.predictedShift))},
                          {"observed_cog", vec(s.observedCog)},
                          {"observed_shift", vec(s.observedShift)},
                          {"observed_shift_ras", s.observedShift ? vec(lpsToRas(*s.observedShift)) : nullptr},
                          {"shift_error", vec(s.shiftError)},
                          {"shift_error_ras", s.shiftError ? vec(lpsToRas(*s.shiftError)) : nullptr},
                          {"shift_error_mm", s.shiftError ? nlohmann::json(s.shiftError->norm()) : nullptr},
                          {"dice", opt(s.dice)},
                          {"hausdorff95_mm", opt(s.hausdorff95Mm)},
                          {"hausdorff_max_mm", opt(s.hausdorffMaxMm)}});
  }
  if (!report.landmarks.empty()) {
    auto& lm = j["landmarks"] = nlohmann::json::array();
    for (const auto& l : report.landmarks)
      lm.push_back({{"label", l.label},
                    {"preop", vec(l.preop)},
                    {"observed", vec(l.observed)},
                    {"predicted", vec(l.predicted)},
                    {"shift_mm", l.shiftMm},
                    {"tre_mm", l.treMm},
                    {"converged", l.converged}});
    const auto s = treSummary(report.landmarks);
    j["tre"] = {{"count", s.count}, {"mean_mm", s.meanMm}, {"max_mm", s.maxMm},
                {"mean_shift_mm", s.meanShiftMm}, {"max_shift_mm", s.maxShiftMm}};
  }
  auto& timings = j["timings"] = nlohmann::json::array();
  for (const auto& t : report.timings) timings.push_back({{"stage", t.name}, {"seconds", t.seconds}});
  j["figures"] = report.figures;
  writeText(path, j.dump(2) + "\n");
}

void writeReportMarkdown(const RegistrationReport& report, const std::filesystem::path& path) {
  std::ostringstream md;
  md << "# Brain-shift registration report" << (report.caseName.empty() ? "" : ": " + report.caseName) << "\n\n";
  md << "Coordinates are LPS millimetres (RAS = −L, −P, S); displacements are warped-preop minus preop "
        "centres of gravity.\n\n";
  md << "- Evidence: " << (report.evidence.empty() ? "(none stated)" : report.evidence) << ", driving "
     << report.drivenNodes << " mesh nodes\n";
  md << "- Modelled: " << (report.modelled.empty() ? "(not stated)" : report.modelled) << "\n";
  for (const auto& n : report.notes) md << "- Note: " << n << "\n";
  md << "- Displacement: max " << fixed(report.maxDisplacementMm) << " mm, mean "
     << fixed(report.meanDisplacementMm) << " mm; min J " << fixed(report.minJacobian, 3) << "\n\n";

  md << "## Structures\n\n";
  md << "| structure | label | preop COG (LPS) | predicted Δ (LPS) | predicted Δ (RAS) | ‖Δ‖ | observed Δ (LPS) | "
        "difference (LPS) | ‖difference‖ | Dice | HD95 | HD max |\n";
  md << "|---|---:|---|---|---|---:|---|---|---:|---:|---:|---:|\n";
  const auto dash = [](const std::optional<double>& v, int d) { return v ? fixed(*v, d) : std::string("–"); };
  for (const auto& s : report.structures) {
    md << "| " << s.name << " | " << s.label << " | " << triple(s.preopCog, 1) << " | " << triple(s.predictedShift)
       << " | " << triple(lpsToRas(s.predictedShift)) << " | " << fixed(s.predictedShift.norm()) << " | "
       << (s.observedShift ? triple(*s.observedShift) : "–") << " | "
       << (s.shiftError ? triple(*s.shiftError) : "–") << " | "
       << (s.shiftError ? fixed(s.shiftError->norm()) : "–") << " | " << dash(s.dice, 3) << " | "
       << dash(s.hausdorff95Mm, 2) << " | " << dash(s.hausdorffMaxMm, 2) << " |\n";
  }
  md << "\nAll lengths in mm. Dice and Hausdorff distances compare the warped preop labels with the intraop "
        "labels; HD95 is the 95th percentile of the symmetric boundary distances.\n\n";

  if (!report.landmarks.empty()) {
    const auto s = treSummary(report.landmarks);
    md << "## Landmarks\n\n";
    md << "TRE over " << s.count << " pairs: mean " << fixed(s.meanMm) << " mm, max " << fixed(s.maxMm)
       << " mm (without registration: mean " << fixed(s.meanShiftMm) << " mm, max " << fixed(s.maxShiftMm)
       << " mm).\n\n";
    md << "| landmark | preop (LPS) | observed (LPS) | predicted (LPS) | shift | TRE |\n";
    md << "|---|---|---|---|---:|---:|\n";
    for (const auto& l : report.landmarks)
      md << "| " << l.label << (l.converged ? "" : " (inversion not converged)") << " | " << triple(l.preop, 1)
         << " | " << triple(l.observed, 1) << " | " << triple(l.predicted, 1) << " | " << fixed(l.shiftMm) << " | "
         << fixed(l.treMm) << " |\n";
    md << "\n";
  }

  md << "## Wall time\n\n| stage | s |\n|---|---:|\n";
  double total = 0;
  for (const auto& t : report.timings) {
    md << "| " << t.name << " | " << fixed(t.seconds) << " |\n";
    total += t.seconds;
  }
  md << "| **total** | **" << fixed(total) << "** |\n\n";

  if (!report.figures.empty()) {
    md << "## Figures\n\n";
    for (const auto& f : report.figures) md << "![" << f << "](" << f << ")\n\n";
  }
  writeText(path, md.str());
}

ReportFiles writeReport(const RegistrationReport& report, const std::filesystem::path& dir,
                        const std::string& base) {
  ReportFiles out;
  const auto add = [&](const std::filesystem::path& p) { out.files.push_back(p); };
  const auto table = [&](const Table& t, const std::string& name) {
    const auto p = dir / (base + "_" + name + ".tsv");
    writeTsvTable(t, p);
    add(p);
    add(schemaPathFor(p));
  };
  writeReportJson(report, dir / (base + ".json"));
  add(dir / (base + ".json"));
  writeReportMarkdown(report, dir / (base + ".md"));
  add(dir / (base + ".md"));
  table(structureTable(report), "structures");
  if (!report.landmarks.empty()) table(landmarkTable(report), "landmarks");
  table(timingTable(report), "timings");

  PointList preop{"COG preop", {}}, predicted{"COG predicted", {}}, observed{"COG observed", {}};
  for (const auto& s : report.structures) {
    preop.points.push_back({s.name, s.preopCog, "preop centre of gravity, label " + std::to_string(s.label)});
    predicted.points.push_back({s.name, s.predictedCog, "warped preop centre of gravity"});
    if (s.observedCog) observed.points.push_back({s.name, *s.observedCog, "intraop centre of gravity"});
  }
  const auto markups = [&](const PointList& l, const std::string& name) {
    const auto p = dir / (name + ".mrk.json");
    writeMarkupsJson(l, p);
    add(p);
  };
  markups(preop, "cog_preop");
  markups(predicted, "cog_predicted");
  if (!observed.points.empty()) markups(observed, "cog_observed");
  return out;
}

}  // namespace brainshift
