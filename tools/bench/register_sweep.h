#pragma once
// bench_register's sweep: the configurations (mesh size with and without refinement around the
// evidence, element, DR tolerance and Newton, parenchyma material, structures modelled, 1 vs 2
// threads, and the elastix peer) and their runs. Each `brainshift register` runs as its own
// process (wall time per stage from its report, peak memory from wait4); every field is scored
// against the case's truth (case_metrics.h) and against the converged fine-mesh reference run.
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "case_metrics.h"

namespace brainshift::bench {

/// One configuration of the sweep.
struct Config {
  std::string group;              ///< sweep it belongs to (reference, mesh, peer, refine, element, ...)
  std::string name;               ///< unique run name (also its output directory)
  std::vector<std::string> args;  ///< brainshift register flags beyond the case's inputs; the peer: its parameter file
  int threads = 2;                ///< OMP_NUM_THREADS (and elastix -threads)
  double sizeMm = 4;              ///< --mesh-size-mm (for the table)
  std::string element = "averaged-pressure", solver = "DR 0.01", material = "Ogden",
              structures = "all";  ///< for the table
  std::string label;              ///< the table's configuration text when not a register run (peer)
};

/// The sweep row that is `register` with every default (RegistrationOptions: 5 mm), for the
/// peer's ratios.
inline constexpr const char* kDefaultRun = "mesh_5";

/// One configuration's run.
struct Run {
  Config c;                             ///< what ran
  bool ok = false;                      ///< it ran to the end and its field was scored
  std::string status;                   ///< the solve's status, or why it failed
  double wallS = 0, peakMb = 0;         ///< process wall time (s) and peak RSS (MiB)
  std::map<std::string, double> stage;  ///< wall time per stage (report.json timings; the peer's programs), s
  int nodes = 0, tets = 0, iterations = 0;  ///< from solve.json (0: not a register run, or none)
  CaseMetrics m;                        ///< scores against the case's truth
  double refMeanMm = NAN, refP95Mm = NAN;  ///< |d − d_reference| over the brain voxels, mean and p95, mm
  /// Sum of the stage times, s.
  double totalSeconds() const;
  /// One stage's time, s; NaN when the run has no such stage.
  double stageSeconds(const std::string& name) const;
};

/// The configurations, in run order: the reference (referenceMm, DR to 0.002 mm), the mesh group
/// at meshSizes with the peer right after its kDefaultRun row (so that the host's drift over the
/// sweep weighs little on their ratio; at the group's end without that row), then the others.
std::vector<Config> sweepConfigs(double referenceMm, const std::vector<double>& meshSizes);

/// How to run the sweep.
struct SweepOptions {
  std::filesystem::path brainshift;     ///< the brainshift program
  std::filesystem::path work;           ///< each run's output goes to work/<name>, emptied first
  std::set<std::string> only;           ///< groups to run (empty: all); the reference always runs
  std::vector<std::string> extraArgs;   ///< appended to every register line
  std::string elastix = "elastix", transformix = "transformix";  ///< the peer's programs
};

/// Runs the configurations of `configs` that `options.only` selects, in order, on the case of
/// `truth`, calling onRun after each (the progress table). A failed run is a row with its
/// status; the peer is left out, with a note on stderr, when elastix cannot be started.
std::vector<Run> runSweep(const CaseTruth& truth, const std::vector<Config>& configs, const SweepOptions& options,
                          const std::function<void(const Run&)>& onRun);

}  // namespace brainshift::bench
