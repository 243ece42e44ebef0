#include "register_tables.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/atomic_write.h"
#include "core/error.h"
#include "format_number.h"

namespace brainshift::bench {

namespace {

std::string orDash(double v, const char* fmt) { return std::isnan(v) ? std::string("—") : formatNumber(v, fmt); }

// A structure's metric, NaN when the run has no such structure.
template <class Get>
double metric(const Run& r, const char* structure, Get get) {
  const StructureMetrics* s = findStructure(r.m, structure);
  return s ? get(*s) : NAN;
}
double cogError(const Run& r, const char* structure) {
  return metric(r, structure, [](const StructureMetrics& s) { return s.cogErrorVsTruthMm; });
}

}  // namespace

void printRunHeader(const std::filesystem::path& caseDir, double referenceMm) {
  std::printf("case %s; brainshift register per configuration (own process); errors against truth/ and "
              "against the %g mm reference\n\n",
              caseDir.c_str(), referenceMm);
  std::printf("%-26s %6s %8s %6s %7s %7s %7s %7s %7s %7s %7s\n", "config", "thr", "tets", "iters", "solve_s",
              "total_s", "peakMB", "tum_mm", "ven_mm", "p95_mm", "ref_p95");
}

void printRunRow(const Run& r) {
  const double tumour = cogError(r, "tumour"), ventricles = cogError(r, "ventricles");
  const char* status = r.ok ? "" : r.status.c_str();
  if (r.c.group == "peer") {
    std::printf("%-26s %6d %8s %6s %7s %7.2f %7.0f %7.2f %7.2f %7.2f %7.3f %s\n", r.c.name.c_str(), r.c.threads, "-",
                "-", "-", r.totalSeconds(), r.peakMb, tumour, ventricles, r.m.fieldErrorP95Mm, r.refP95Mm, status);
  } else {
    const double solve = r.stage.count("solve") ? r.stage.at("solve") : 0.0;
    std::printf("%-26s %6d %8d %6d %7.2f %7.2f %7.0f %7.2f %7.2f %7.2f %7.3f %s\n", r.c.name.c_str(), r.c.threads,
                r.tets, r.iterations, solve, r.totalSeconds(), r.peakMb, tumour, ventricles, r.m.fieldErrorP95Mm,
                r.refP95Mm, status);
  }
  std::fflush(stdout);
}

std::string sweepCsv(const std::vector<Run>& runs) {
  std::ostringstream o;
  o << "group,name,size_mm,element,solver,material,structures,threads,nodes,tets,iterations,status,read_s,mesh_s,"
       "setup_s,solve_s,warp_s,write_s,report_s,total_s,wall_s,peak_rss_mb,tumour_cog_err_mm,ventricles_cog_err_mm,"
       "tumour_hd95_mm,ventricles_hd95_mm,tumour_dice,ventricles_dice,field_err_mean_mm,field_err_p95_mm,"
       "ref_err_mean_mm,ref_err_p95_mm,tre_mean_mm,tre_max_mm\n";
  const auto hd95 = [](const StructureMetrics& s) { return s.hausdorff95Mm; };
  const auto dice = [](const StructureMetrics& s) { return s.dice; };
  for (const Run& r : runs) {
    o << r.c.group << ',' << r.c.name << ',' << r.c.sizeMm << ",\"" << r.c.element << "\"," << r.c.solver << ','
      << r.c.material << ",\"" << r.c.structures << "\"," << r.c.threads << ',' << r.nodes << ',' << r.tets << ','
      << r.iterations << ',' << r.status;
    for (const char* s : {"read", "mesh", "setup", "solve", "warp", "write", "report"}) o << ',' << r.stageSeconds(s);
    o << ',' << r.totalSeconds() << ',' << r.wallS << ',' << r.peakMb << ',' << cogError(r, "tumour") << ','
      << cogError(r, "ventricles") << ',' << metric(r, "tumour", hd95) << ',' << metric(r, "ventricles", hd95) << ','
      << metric(r, "tumour", dice) << ',' << metric(r, "ventricles", dice) << ',' << r.m.fieldErrorMeanMm << ','
      << r.m.fieldErrorP95Mm << ',' << r.refMeanMm << ',' << r.refP95Mm << ',' << r.m.tre.meanMm << ','
      << r.m.tre.maxMm << '\n';
  }
  return o.str();
}

namespace {

// The table's rows, one per run.
void writeTableRows(std::ostream& t, const std::vector<Run>& runs) {
  for (const Run& r : runs) {
    const std::string config = !r.c.label.empty() ? r.c.label
                                                   : formatNumber(r.c.sizeMm) + " mm, " + r.c.element + ", " +
                                                         r.c.solver + ", " + r.c.material + ", " + r.c.structures;
    t << "| " << r.c.group << " | " << config << " | " << r.c.threads << " | "
      << (r.tets ? std::to_string(r.tets) : "—") << " | " << (r.iterations ? std::to_string(r.iterations) : "—")
      << " | ";
    if (!r.ok) {
      t << "| | | " << formatNumber(r.peakMb, "%.0f") << " | " << r.status << " | | | | |\n";
      continue;
    }
    const double ventriclesHd95 = metric(r, "ventricles", [](const StructureMetrics& s) { return s.hausdorff95Mm; });
    t << orDash(r.stageSeconds("mesh"), "%.2f") << " | " << orDash(r.stageSeconds("solve"), "%.2f") << " | "
      << formatNumber(r.totalSeconds(), "%.2f") << " | " << formatNumber(r.peakMb, "%.0f") << " | "
      << formatNumber(cogError(r, "tumour"), "%.3f") << " | " << formatNumber(cogError(r, "ventricles"), "%.3f")
      << " | " << formatNumber(ventriclesHd95, "%.2f") << " | " << formatNumber(r.m.fieldErrorMeanMm, "%.3f")
      << " / " << formatNumber(r.m.fieldErrorP95Mm, "%.3f") << " | "
      << (r.c.group == "reference" ? std::string("—") : formatNumber(r.refP95Mm, "%.3f")) << " |\n";
  }
}

// The peer against register's default, from the same run.
void writePeerRatios(std::ostream& t, const Run& def, const Run& peer) {
  auto cog = [](const Run& r, const char* name, bool observed) {
    return metric(r, name, [&](const StructureMetrics& s) { return observed ? s.cogErrorVsObservedMm : s.cogErrorVsTruthMm; });
  };
  auto mm = [](double v) { return formatNumber(v, "%.3f"); };
  t << "\n**Peer, same run:** elastix + transformix " << formatNumber(peer.wallS, "%.2f")
    << " s against `register`'s default (" << kDefaultRun << ") " << formatNumber(def.wallS, "%.2f")
    << " s, process wall times: **" << formatNumber(peer.wallS / def.wallS, "%.2f")
    << "×**. COG error against the truth-warped labels, brainshift / elastix: tumour " << mm(cog(def, "tumour", false))
    << " / " << mm(cog(peer, "tumour", false)) << " mm, ventricles " << mm(cog(def, "ventricles", false)) << " / "
    << mm(cog(peer, "ventricles", false)) << " mm; against the observed labelmap: tumour "
    << mm(cog(def, "tumour", true)) << " / " << mm(cog(peer, "tumour", true)) << " mm, ventricles "
    << mm(cog(def, "ventricles", true)) << " / " << mm(cog(peer, "ventricles", true)) << " mm. Field error mean "
    << mm(def.m.fieldErrorMeanMm) << " / " << mm(peer.m.fieldErrorMeanMm) << " mm, landmark TRE mean "
    << formatNumber(def.m.tre.meanMm, "%.2f") << " / " << formatNumber(peer.m.tre.meanMm, "%.2f") << " mm.\n";
}

}  // namespace

std::string sweepMarkdown(const std::vector<Run>& runs, const std::vector<std::string>& extraArgs) {
  std::ostringstream t;
  t << "| group | configuration | threads | tets | DR steps / Newton its | mesh s | solve s | total s | peak MB | "
       "tumour COG err mm | ventricles COG err mm | ventricles HD95 mm | field err mean / p95 mm | vs reference p95 mm |\n"
       "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  writeTableRows(t, runs);
  const Run *def = nullptr, *peer = nullptr;
  for (const Run& r : runs) {
    if (r.ok && r.c.name == kDefaultRun) def = &r;
    if (r.ok && r.c.group == "peer") peer = &r;
  }
  if (!extraArgs.empty()) {
    t << "\nEvery `register` row ran with the extra arguments `";
    for (std::size_t i = 0; i < extraArgs.size(); ++i) t << (i ? " " : "") << extraArgs[i];
    t << "` (the table's labels do not show them).\n";
  }
  if (peer && !def)
    std::fprintf(stderr, "no %s row (give --mesh-sizes with 5 and the mesh group): no peer ratio line\n", kDefaultRun);
  if (def && peer) writePeerRatios(t, *def, *peer);
  return t.str();
}

void replaceDocTable(const std::filesystem::path& doc, const std::string& table) {
  std::ifstream in(doc);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string b = "<!-- bench_register:begin -->", e = "<!-- bench_register:end -->";
  const auto i0 = text.find(b), i1 = text.find(e);
  if (i0 == std::string::npos || i1 == std::string::npos || i1 < i0)
    throw InputError(doc.string() + ": no " + b + " ... " + e + " markers");
  text = text.substr(0, i0 + b.size()) + "\n" + table + text.substr(i1);
  writeAtomically(doc, [&](const std::filesystem::path& tmp) { std::ofstream(tmp) << text; });
}

}  // namespace brainshift::bench
