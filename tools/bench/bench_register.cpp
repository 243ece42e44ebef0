// Speed against error (not a test): `brainshift register` on a synthetic case over a sweep
// of model choices — mesh size (with and without refinement around the evidence), element,
// DR tolerance and Newton, parenchyma material, structures modelled, 1 vs 2 threads — each
// run as its own process (wall time per stage from its report, peak memory from wait4),
// scored against the case's truth with the same metrics as the elastix comparison
// (case_metrics.h) and against a converged fine-mesh reference run. The `peer` group runs
// elastix + transformix (tools/bench/elastix/bspline_ncc.txt, as bench_elastix does) on the
// same pair in the same run, scored the same way, with its ratios to register's default.
// Writes CSV, a Markdown table (also into docs/benchmarks.md between the markers
// <!-- bench_register:begin --> and <!-- bench_register:end --> when --doc is given) and
// PNG plots (tools/bench/plot_bench_register.py, Debian's python3-matplotlib).
//
// Usage: bench_register --case DIR [--brainshift PATH] [--work DIR] [--csv FILE] [--md FILE]
//        [--doc docs/benchmarks.md] [--plots DIR] [--only group,group] [--reference-mm H]
//        [--mesh-sizes 6,5,4] (the mesh group's sizes; default 6, 5, 4, 3, 2.5, 2, 1.5)
//        [--extra-args "ARGS"] (appended to every configuration's `register` line, split at spaces;
//        an option a configuration already sets, e.g. --mesh-size-mm, makes that run fail)
//        [--elastix BIN] [--transformix BIN] (the peer group's programs; looked up on PATH, as is
//        a --brainshift without a slash; no elastix: the peer row is left out with a note)
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "case_metrics.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "warp/displacement_field_io.h"

extern char** environ;

using namespace brainshift;
namespace fs = std::filesystem;

namespace {

struct Config {
  std::string group;              // sweep it belongs to (mesh, refine, element, ...)
  std::string name;               // unique run name
  std::vector<std::string> args;  // brainshift register flags beyond the case's inputs
  int threads = 2;                // OMP_NUM_THREADS
  double sizeMm = 4;              // --mesh-size-mm (for the table)
  std::string element = "averaged-pressure", solver = "DR 0.01", material = "Ogden",
              structures = "all";  // for the table
  std::string label;              // the table's configuration text when not a register run (peer)
};

// The sweep row that is `register` with every default (RegistrationOptions: 5 mm), for the
// peer's ratios.
constexpr const char* kDefaultRun = "mesh_5";

struct Run {
  Config c;
  bool ok = false;
  std::string status;
  double wallS = 0, peakMb = 0;
  std::map<std::string, double> stage;  // report.json timings
  int nodes = 0, tets = 0, iterations = 0;
  bench::CaseMetrics m;
  double refMeanMm = NAN, refP95Mm = NAN;  // |d − d_reference| over the brain voxels
  double totalSeconds() const {  // sum of the report's stage times
    double t = 0;
    for (const auto& [k, v] : stage) t += v;
    return t;
  }
};

std::string str(double v, const char* fmt = "%g") {
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

std::vector<Config> sweep(double referenceMm, const std::vector<double>& meshSizes) {
  std::vector<Config> v;
  auto add = [&](std::string group, std::string name, std::vector<std::string> extra, double size) {
    Config c;
    c.group = std::move(group);
    c.name = std::move(name);
    c.sizeMm = size;
    c.args = {"--mesh-size-mm", str(size)};
    c.args.insert(c.args.end(), extra.begin(), extra.end());
    v.push_back(c);
    return &v.back();
  };
  add("reference", "reference", {"--tolerance-mm", "0.002"}, referenceMm)->solver = "DR 0.002";
  // The peer runs right after register's default row, so that the host's drift over the
  // sweep weighs little on their ratio.
  Config peer;
  peer.group = "peer";
  peer.name = "elastix_ncc";
  peer.label = "elastix B-spline, normalised correlation, 15 mm grid (bspline_ncc.txt) + transformix";
  peer.args = {(fs::path(BRAINSHIFT_SOURCE_DIR) / "tools/bench/elastix/bspline_ncc.txt").string()};
  peer.material = peer.structures = peer.element = peer.solver = "";
  peer.sizeMm = NAN;
  bool peerAdded = false;
  for (double s : meshSizes) {
    add("mesh", "mesh_" + str(s), {}, s);
    if (v.back().name == kDefaultRun) v.push_back(peer), peerAdded = true;
  }
  if (!peerAdded) v.push_back(peer);
  for (double s : {6.0, 4.0}) {
    auto* c = add("refine", "refine_" + str(s) + "_2.5", {"--refine-evidence-mm", "2.5"}, s);
    c->element = "averaged-pressure, 2.5 mm at the craniotomy";
  }
  add("refine", "tumour_4_2.5", {"--label-size", "3:2.5"}, 4.0)->element = "averaged-pressure, tumour 2.5 mm";
  for (double s : {6.0, 4.0}) add("element", "linear_" + str(s), {"--element", "linear"}, s)->element = "linear";
  add("element", "quadratic_6", {"--element", "quadratic"}, 6.0)->element = "quadratic";
  for (double t : {0.1, 0.03, 0.003}) add("tolerance", "tol_" + str(t), {"--tolerance-mm", str(t)}, 4.0)->solver = "DR " + str(t);
  // Newton does not converge on the faceted skull (docs/benchmarks.md): the solvers are
  // compared on the smoothed skull and without the skull, DR beside Newton.
  for (const char* skull : {"smoothed_skull", "no_contact"})
    for (const char* solver : {"newton", "dr"}) {
      const bool smoothed = std::string(skull) == "smoothed_skull";
      auto* c = add("solver", std::string(solver) + "_6_" + skull,
                    smoothed ? std::vector<std::string>{"--skull-surface", "smoothed"} : std::vector<std::string>{"--no-contact"},
                    6.0);
      if (std::string(solver) == "newton") c->args.insert(c->args.end(), {"--solver", "newton"});
      c->solver = std::string(solver) == "newton" ? "Newton" : "DR 0.01";
      c->structures = smoothed ? "all, smoothed skull" : "all, no skull contact";
    }
  // Against the default (Ogden, the mesh group's 5 mm row), at the default size.
  add("material", "neo_hookean_5", {"--parenchyma", "neo-hookean"}, 5.0)->material = "neo-Hookean";
  add("material", "bimodular_5", {"--parenchyma", "bimodular"}, 5.0)->material = "bimodular";
  add("structures", "parenchyma_only_4", {"--ventricle-e", "0", "--tumour-stiffness", "1"}, 4.0)->structures =
      "parenchyma only";
  add("structures", "ventricles_soft_4", {"--tumour-stiffness", "1"}, 4.0)->structures = "+ ventricles soft";
  add("structures", "ventricles_void_4", {"--void-labels", "2", "--tumour-stiffness", "1"}, 4.0)->structures =
      "+ ventricles void";
  add("structures", "ventricles_void_tumour_4", {"--void-labels", "2"}, 4.0)->structures = "+ ventricles void + tumour";
  auto* one = add("threads", "threads1_4", {}, 4.0);
  one->threads = 1;
  return v;
}

// Runs `argv` with OMP_NUM_THREADS = threads; returns the exit code, wall time and peak RSS.
int spawnTimed(const std::vector<std::string>& argv, int threads, double& wallS, double& peakMb) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("OMP_NUM_THREADS=", 0) != 0) env.emplace_back(*e);
  env.push_back("OMP_NUM_THREADS=" + std::to_string(threads));
  std::vector<char*> a, e;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  for (const auto& s : env) e.push_back(const_cast<char*>(s.c_str()));
  e.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);  // the COG table: we read report.json
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  if (posix_spawnp(&pid, a[0], &fa, nullptr, a.data(), e.data()) != 0) {
    posix_spawn_file_actions_destroy(&fa);
    throw InputError(argv[0] + ": cannot run (not installed, or not on PATH?)");
  }
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  wallS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  peakMb = ru.ru_maxrss / 1024.0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

nlohmann::json readJson(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw InputError(p.string() + ": missing");
  return nlohmann::json::parse(f);
}

// mean and 95th percentile of |a − b| over the voxels whose truth-warped label is brain.
std::pair<double, double> fieldDifference(const bench::CaseTruth& t, const DisplacementImage& a,
                                          const DisplacementImage& b) {
  std::vector<double> e;
  const std::set<Label> brain{1, 2, 3, 4};
  for (std::size_t i = 0; i < t.truthWarped.data.size(); ++i)
    if (brain.count(t.truthWarped.data[i]))
      e.push_back((a.data[i] - b.data[i]).cast<double>().norm());
  if (e.empty()) return {NAN, NAN};
  double mean = 0;
  for (double x : e) mean += x;
  std::nth_element(e.begin(), e.begin() + static_cast<long>(0.95 * (e.size() - 1)), e.end());
  return {mean / static_cast<double>(e.size()), e[static_cast<std::size_t>(0.95 * (e.size() - 1))]};
}

const bench::StructureMetrics* structure(const bench::CaseMetrics& m, const std::string& name) {
  for (const auto& s : m.structures)
    if (s.name == name) return &s;
  return nullptr;
}

// The peer: elastix (fixed = intraop T1, moving = preop T1, parameter file c.args[0]) then
// transformix -def all, each its own timed process; the stages are their wall times (the
// bench's own read of the field is not timed). transformix's deformationField (T(x) − x on the intraop grid) is already
// a resampling field in brainshift's convention. Returns the field; sets r.ok and r.status.
// Throws InputError when elastix cannot be started (not installed).
DisplacementImage runPeer(const Config& c, const fs::path& caseDir, const fs::path& out, const std::string& elastix,
                          const std::string& transformix, Run& r) {
  const fs::path tout = out / "transformix";
  fs::create_directories(tout);
  double wall = 0, peak = 0;
  int rc = spawnTimed({elastix, "-f", (caseDir / "intraop_t1.nrrd").string(), "-m",
                       (caseDir / "preop_t1.nrrd").string(), "-p", c.args.at(0), "-out", out.string(), "-threads",
                       std::to_string(c.threads)},
                      c.threads, wall, peak);
  r.stage["elastix"] = wall;
  r.wallS = wall;
  r.peakMb = peak;
  if (rc == 0) {
    rc = spawnTimed({transformix, "-def", "all", "-tp", (out / "TransformParameters.0.txt").string(), "-out",
                     tout.string(), "-threads", std::to_string(c.threads)},
                    c.threads, wall, peak);
    r.stage["transformix"] = wall;
    r.wallS += wall;
    r.peakMb = std::max(r.peakMb, peak);
  }
  if (rc != 0) {
    r.status = "exit " + std::to_string(rc) + " (log in " + out.string() + ")";
    return {};
  }
  for (const auto& e : fs::directory_iterator(tout))
    if (e.path().stem() == "deformationField") {  // the bench's read, not elastix's work: not timed
      DisplacementImage field = readDisplacementField(e.path());
      r.ok = true;
      r.status = "done";
      return field;
    }
  r.status = "no deformationField in " + tout.string();
  return {};
}

std::string orDash(double v, const char* fmt) { return std::isnan(v) ? std::string("—") : str(v, fmt); }

}  // namespace

int main(int argc, char** argv) {
  fs::path caseDir, brainshift = BRAINSHIFT_EXECUTABLE;
  fs::path work = fs::temp_directory_path() / "brainshift_bench_register", csv = "bench_register.csv",
           md = "bench_register.md", doc, plots;
  std::set<std::string> only;
  std::vector<std::string> extraArgs;  // appended to every register line (--extra-args)
  std::string elastixBin = "elastix", transformixBin = "transformix";
  double referenceMm = 2.0;
  std::vector<double> meshSizes{6.0, 5.0, 4.0, 3.0, 2.5, 2.0, 1.5};
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw InputError(k + ": needs a value");
      return argv[++i];
    };
    if (k == "--case") caseDir = next();
    else if (k == "--brainshift") brainshift = next();
    else if (k == "--work") work = next();
    else if (k == "--csv") csv = next();
    else if (k == "--md") md = next();
    else if (k == "--doc") doc = next();
    else if (k == "--plots") plots = next();
    else if (k == "--reference-mm") referenceMm = std::stod(next());
    else if (k == "--mesh-sizes") {
      meshSizes.clear();
      std::stringstream ss(next());
      for (std::string v; std::getline(ss, v, ',');) meshSizes.push_back(std::stod(v));
    } else if (k == "--elastix") {
      elastixBin = next();
    } else if (k == "--transformix") {
      transformixBin = next();
    } else if (k == "--extra-args") {
      std::stringstream ss(next());
      for (std::string w; ss >> w;) extraArgs.push_back(w);
    } else if (k == "--only") {
      std::stringstream ss(next());
      for (std::string g; std::getline(ss, g, ',');) only.insert(g);
    } else {
      std::fprintf(stderr,
                   "usage: bench_register --case DIR [--brainshift PATH] [--work DIR] [--csv FILE] [--md FILE] "
                   "[--doc docs/benchmarks.md] [--plots DIR] [--only group,...] [--reference-mm H] [--mesh-sizes 6,5,4] "
                   "[--extra-args \"ARGS\"] [--elastix BIN] [--transformix BIN]\n");
      return 2;
    }
  }
  if (caseDir.empty()) {
    std::fprintf(stderr, "--case: give a case made by `brainshift phantom --out DIR --intraop PRESET`\n");
    return 2;
  }
  try {
    const bench::CaseTruth truth = bench::loadCaseTruth(caseDir);
    std::vector<Run> runs;
    DisplacementImage reference;
    bool haveReference = false;
    std::vector<Config> configs = sweep(referenceMm, meshSizes);
    std::printf("case %s; brainshift register per configuration (own process); errors against truth/ and "
                "against the %g mm reference\n\n",
                caseDir.c_str(), referenceMm);
    std::printf("%-26s %6s %8s %6s %7s %7s %7s %7s %7s %7s %7s\n", "config", "thr", "tets", "iters", "solve_s",
                "total_s", "peakMB", "tum_mm", "ven_mm", "p95_mm", "ref_p95");
    for (const Config& c : configs) {
      if (!only.empty() && !only.count(c.group) && c.group != "reference") continue;
      Run r;
      r.c = c;
      const fs::path out = work / c.name;
      fs::remove_all(out);
      if (c.group == "peer") {
        try {
          const DisplacementImage field = runPeer(c, caseDir, out, elastixBin, transformixBin, r);
          if (r.ok) {
            r.m = bench::scoreField(truth, field, c.name);
            if (haveReference) std::tie(r.refMeanMm, r.refP95Mm) = fieldDifference(truth, field, reference);
          }
        } catch (const InputError& e) {  // elastix missing: leave the row out, keep the sweep
          std::fprintf(stderr, "peer left out: %s\n", e.what());
          continue;
        } catch (const std::exception& e) {  // a bad elastix output must not lose the sweep
          r.ok = false;
          r.status = std::string("failed: ") + e.what();
        }
        const auto* tu = structure(r.m, "tumour");
        const auto* ve = structure(r.m, "ventricles");
        std::printf("%-26s %6d %8s %6s %7s %7.2f %7.0f %7.2f %7.2f %7.2f %7.3f %s\n", c.name.c_str(), c.threads, "-",
                    "-", "-", r.totalSeconds(), r.peakMb, tu ? tu->cogErrorVsTruthMm : NAN,
                    ve ? ve->cogErrorVsTruthMm : NAN, r.m.fieldErrorP95Mm, r.refP95Mm, r.ok ? "" : r.status.c_str());
        std::fflush(stdout);
        runs.push_back(r);
        continue;
      }
      std::vector<std::string> a{brainshift.string(),
                                 "register",
                                 "--preop", (caseDir / "preop_t1.nrrd").string(),
                                 "--labels", (caseDir / "preop_labels.nrrd").string(),
                                 "--intraop-surface", (caseDir / "exposed_cortex.vtp").string(),
                                 "--intraop-labels", (caseDir / "intraop_labels.nrrd").string(),
                                 "--intraop-image", (caseDir / "intraop_t1.nrrd").string(),
                                 "--out", out.string(),
                                 "--no-figures", "--quiet"};
      a.insert(a.end(), c.args.begin(), c.args.end());
      a.insert(a.end(), extraArgs.begin(), extraArgs.end());
      const int rc = spawnTimed(a, c.threads, r.wallS, r.peakMb);
      if (fs::exists(out / "solve.json")) {
        const auto s = readJson(out / "solve.json");
        r.status = s.value("status", "?");
        r.iterations = s.value("iterations", 0);
        r.nodes = s.value("nodes", 0);
        r.tets = s.value("tets", 0);
      }
      r.ok = rc == 0 && fs::exists(out / "displacement_field.nrrd");
      if (r.ok) {
        const nlohmann::json report = readJson(out / "report.json");
        for (const auto& t : report.at("timings"))
          r.stage[t.at("stage").get<std::string>()] = t.at("seconds").get<double>();
        const DisplacementImage field = readDisplacementField(out / "displacement_field.nrrd");
        r.m = bench::scoreField(truth, field, c.name);
        if (c.group == "reference") {
          reference = field;
          haveReference = true;
        }
        if (haveReference) std::tie(r.refMeanMm, r.refP95Mm) = fieldDifference(truth, field, reference);
      } else if (r.status.empty()) {
        r.status = "exit " + std::to_string(rc);
      }
      const double total = r.totalSeconds();
      const auto* tu = structure(r.m, "tumour");
      const auto* ve = structure(r.m, "ventricles");
      std::printf("%-26s %6d %8d %6d %7.2f %7.2f %7.0f %7.2f %7.2f %7.2f %7.3f %s\n", c.name.c_str(), c.threads,
                  r.tets, r.iterations, r.stage["solve"], total, r.peakMb, tu ? tu->cogErrorVsTruthMm : NAN,
                  ve ? ve->cogErrorVsTruthMm : NAN, r.m.fieldErrorP95Mm, r.refP95Mm, r.ok ? "" : r.status.c_str());
      std::fflush(stdout);
      runs.push_back(r);
    }

    // CSV: one row per run.
    std::ostringstream o;
    o << "group,name,size_mm,element,solver,material,structures,threads,nodes,tets,iterations,status,read_s,mesh_s,"
         "setup_s,solve_s,warp_s,write_s,report_s,total_s,wall_s,peak_rss_mb,tumour_cog_err_mm,ventricles_cog_err_mm,"
         "tumour_hd95_mm,ventricles_hd95_mm,tumour_dice,ventricles_dice,field_err_mean_mm,field_err_p95_mm,"
         "ref_err_mean_mm,ref_err_p95_mm,tre_mean_mm,tre_max_mm\n";
    for (const Run& r : runs) {
      const double total = r.totalSeconds();
      const auto* tu = structure(r.m, "tumour");
      const auto* ve = structure(r.m, "ventricles");
      auto st = [&](const char* k) { return r.stage.count(k) ? r.stage.at(k) : NAN; };
      o << r.c.group << ',' << r.c.name << ',' << r.c.sizeMm << ",\"" << r.c.element << "\"," << r.c.solver << ','
        << r.c.material << ",\"" << r.c.structures << "\"," << r.c.threads << ',' << r.nodes << ',' << r.tets << ','
        << r.iterations << ',' << r.status << ',' << st("read") << ',' << st("mesh") << ',' << st("setup") << ','
        << st("solve") << ',' << st("warp") << ',' << st("write") << ',' << st("report") << ',' << total << ','
        << r.wallS << ',' << r.peakMb << ',' << (tu ? tu->cogErrorVsTruthMm : NAN) << ','
        << (ve ? ve->cogErrorVsTruthMm : NAN) << ',' << (tu ? tu->hausdorff95Mm : NAN) << ','
        << (ve ? ve->hausdorff95Mm : NAN) << ',' << (tu ? tu->dice : NAN) << ',' << (ve ? ve->dice : NAN) << ','
        << r.m.fieldErrorMeanMm << ',' << r.m.fieldErrorP95Mm << ',' << r.refMeanMm << ',' << r.refP95Mm << ','
        << r.m.tre.meanMm << ',' << r.m.tre.maxMm << '\n';
    }
    writeAtomically(csv, [&](const fs::path& tmp) { std::ofstream(tmp) << o.str(); });

    // Markdown table.
    std::ostringstream t;
    t << "| group | configuration | threads | tets | DR steps / Newton its | mesh s | solve s | total s | peak MB | "
         "tumour COG err mm | ventricles COG err mm | ventricles HD95 mm | field err mean / p95 mm | vs reference p95 mm |\n"
         "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const Run& r : runs) {
      const double total = r.totalSeconds();
      const auto* tu = structure(r.m, "tumour");
      const auto* ve = structure(r.m, "ventricles");
      const std::string config = !r.c.label.empty() ? r.c.label
                                                     : str(r.c.sizeMm) + " mm, " + r.c.element + ", " + r.c.solver + ", " +
                                                           r.c.material + ", " + r.c.structures;
      t << "| " << r.c.group << " | " << config << " | " << r.c.threads << " | "
        << (r.tets ? std::to_string(r.tets) : "—") << " | " << (r.iterations ? std::to_string(r.iterations) : "—")
        << " | ";
      if (!r.ok) {
        t << "| | | " << str(r.peakMb, "%.0f") << " | " << r.status << " | | | | |\n";
        continue;
      }
      auto st = [&](const char* k) { return r.stage.count(k) ? r.stage.at(k) : NAN; };
      t << orDash(st("mesh"), "%.2f") << " | " << orDash(st("solve"), "%.2f") << " | " << str(total, "%.2f")
        << " | " << str(r.peakMb, "%.0f") << " | " << str(tu ? tu->cogErrorVsTruthMm : NAN, "%.3f") << " | "
        << str(ve ? ve->cogErrorVsTruthMm : NAN, "%.3f") << " | " << str(ve ? ve->hausdorff95Mm : NAN, "%.2f")
        << " | " << str(r.m.fieldErrorMeanMm, "%.3f") << " / " << str(r.m.fieldErrorP95Mm, "%.3f") << " | "
        << (r.c.group == "reference" ? std::string("—") : str(r.refP95Mm, "%.3f")) << " |\n";
    }
    // The peer against register's default, from this run.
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
    if (def && peer) {
      auto cog = [](const Run& r, const char* name, bool observed) {
        const auto* s = structure(r.m, name);
        return s ? (observed ? s->cogErrorVsObservedMm : s->cogErrorVsTruthMm) : NAN;
      };
      t << "\n**Peer, same run:** elastix + transformix " << str(peer->wallS, "%.2f") << " s against `register`'s default ("
        << kDefaultRun << ") " << str(def->wallS, "%.2f") << " s, process wall times: **" << str(peer->wallS / def->wallS, "%.2f")
        << "×**. COG error against the truth-warped labels, brainshift / elastix: tumour " << str(cog(*def, "tumour", false), "%.3f")
        << " / " << str(cog(*peer, "tumour", false), "%.3f") << " mm, ventricles " << str(cog(*def, "ventricles", false), "%.3f")
        << " / " << str(cog(*peer, "ventricles", false), "%.3f") << " mm; against the observed labelmap: tumour "
        << str(cog(*def, "tumour", true), "%.3f") << " / " << str(cog(*peer, "tumour", true), "%.3f") << " mm, ventricles "
        << str(cog(*def, "ventricles", true), "%.3f") << " / " << str(cog(*peer, "ventricles", true), "%.3f")
        << " mm. Field error mean " << str(def->m.fieldErrorMeanMm, "%.3f") << " / " << str(peer->m.fieldErrorMeanMm, "%.3f")
        << " mm, landmark TRE mean " << str(def->m.tre.meanMm, "%.2f") << " / " << str(peer->m.tre.meanMm, "%.2f") << " mm.\n";
    }
    writeAtomically(md, [&](const fs::path& tmp) { std::ofstream(tmp) << t.str(); });
    if (!doc.empty()) {
      std::ifstream in(doc);
      std::stringstream ss;
      ss << in.rdbuf();
      std::string text = ss.str();
      const std::string b = "<!-- bench_register:begin -->", e = "<!-- bench_register:end -->";
      const auto i0 = text.find(b), i1 = text.find(e);
      if (i0 == std::string::npos || i1 == std::string::npos || i1 < i0)
        throw InputError(doc.string() + ": no " + b + " ... " + e + " markers");
      text = text.substr(0, i0 + b.size()) + "\n" + t.str() + text.substr(i1);
      writeAtomically(doc, [&](const fs::path& tmp) { std::ofstream(tmp) << text; });
    }
    if (!plots.empty()) {
      const fs::path script = fs::path(BRAINSHIFT_SOURCE_DIR) / "tools/bench/plot_bench_register.py";
      const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + csv.string() + "' '" + plots.string() + "'";
      std::printf("\n%s\n", cmd.c_str());
      if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "plotting failed (python3-matplotlib installed?)\n");
    }
    std::printf("\nwrote %s, %s%s%s\n", csv.c_str(), md.c_str(), doc.empty() ? "" : ", ", doc.c_str());
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bench_register: %s\n", ex.what());
    return 3;
  }
  return 0;
}
