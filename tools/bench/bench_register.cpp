// Speed against error (not a test): `brainshift register` on a synthetic case over a sweep
// of model choices (register_sweep.h), each run as its own process and scored against the
// case's truth with the same metrics as the elastix comparison (case_metrics.h) and against a
// converged fine-mesh reference run; the `peer` group runs elastix + transformix
// (elastix_runner.h, tools/bench/elastix/bspline_ncc.txt) on the same pair in the same run,
// scored the same way, with its ratios to register's default. Writes CSV, a Markdown table
// (register_tables.h; also into docs/benchmarks.md between the markers when --doc is given) and
// PNG plots (tools/bench/plot_bench_register.py, Debian's python3-matplotlib). Options: --help.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_write.h"
#include "parse_command_line.h"
#include "register_sweep.h"
#include "register_tables.h"

using namespace brainshift;
using namespace brainshift::bench;
namespace fs = std::filesystem;

namespace {

// The PNG plots of the CSV into `dir`; a failure is a note, not an error.
void plot(const fs::path& csv, const fs::path& dir) {
  const fs::path script = fs::path(BRAINSHIFT_SOURCE_DIR) / "tools/bench/plot_bench_register.py";
  const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + csv.string() + "' '" + dir.string() + "'";
  std::printf("\n%s\n", cmd.c_str());
  if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "plotting failed (python3-matplotlib installed?)\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string caseDir, csv = "bench_register.csv", md = "bench_register.md", doc, plots, extraArgs;
  std::vector<std::string> only;
  double referenceMm = 2.0;
  std::vector<double> meshSizes{6.0, 5.0, 4.0, 3.0, 2.5, 2.0, 1.5};
  SweepOptions sweep;
  sweep.brainshift = BRAINSHIFT_EXECUTABLE;
  sweep.work = fs::temp_directory_path() / "brainshift_bench_register";
  std::string brainshiftBin = sweep.brainshift.string(), work = sweep.work.string();

  CLI::App app{"bench_register: speed against error of `brainshift register` over a sweep of model choices on one "
               "synthetic case, with elastix as its peer; prints a table, writes CSV, Markdown and PNG plots"};
  app.add_option("--case", caseDir, "the case: a directory made by `brainshift phantom --out DIR --intraop PRESET`")
      ->required();
  app.add_option("--brainshift", brainshiftBin, "the brainshift program (looked up on PATH when it has no slash)")
      ->capture_default_str();
  app.add_option("--work", work, "each run's output goes to WORK/<configuration>")->capture_default_str();
  app.add_option("--csv", csv, "CSV file to write, one row per run")->capture_default_str();
  app.add_option("--md", md, "Markdown table to write")->capture_default_str();
  app.add_option("--doc", doc, "also put the Markdown table into this file (docs/benchmarks.md) between "
                               "<!-- bench_register:begin --> and <!-- bench_register:end -->");
  app.add_option("--plots", plots, "write the PNG plots into this directory (python3-matplotlib)");
  app.add_option("--only", only, "groups to run, comma separated (reference, mesh, peer, refine, element, tolerance, "
                                 "solver, material, structures, threads; default all); the reference always runs")
      ->delimiter(',');
  app.add_option("--reference-mm", referenceMm, "mesh size of the reference run (DR to 0.002 mm), mm")
      ->capture_default_str();
  app.add_option("--mesh-sizes", meshSizes, "the mesh group's sizes, mm, comma separated (the peer's ratios need 5)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--extra-args", extraArgs, "appended to every configuration's `register` line, split at spaces (an "
                                            "option a configuration already sets, e.g. --mesh-size-mm, makes that run fail)");
  app.add_option("--elastix", sweep.elastix, "the peer's elastix program (looked up on PATH; absent: the peer row is "
                                             "left out with a note)")
      ->capture_default_str();
  app.add_option("--transformix", sweep.transformix, "the peer's transformix program (looked up on PATH)")
      ->capture_default_str();
  if (const auto rc = parseCommandLine(app, argc, argv)) return *rc;
  sweep.brainshift = brainshiftBin;
  sweep.work = work;
  sweep.only = std::set<std::string>(only.begin(), only.end());
  std::istringstream words(extraArgs);
  for (std::string w; words >> w;) sweep.extraArgs.push_back(w);

  try {
    const CaseTruth truth = loadCaseTruth(caseDir);
    printRunHeader(caseDir, referenceMm);
    const std::vector<Run> runs = runSweep(truth, sweepConfigs(referenceMm, meshSizes), sweep, printRunRow);
    const std::string csvText = sweepCsv(runs), table = sweepMarkdown(runs, sweep.extraArgs);
    writeAtomically(csv, [&](const fs::path& tmp) { std::ofstream(tmp) << csvText; });
    writeAtomically(md, [&](const fs::path& tmp) { std::ofstream(tmp) << table; });
    if (!doc.empty()) replaceDocTable(doc, table);
    if (!plots.empty()) plot(csv, plots);
    std::printf("\nwrote %s, %s%s%s\n", csv.c_str(), md.c_str(), doc.empty() ? "" : ", ", doc.c_str());
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bench_register: %s\n", ex.what());
    return 3;
  }
  return 0;
}
