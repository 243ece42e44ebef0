#pragma once
// elastix + transformix on a synthetic case, the intensity-registration peer of the benchmarks
// (bench_elastix, bench_register's `peer` group): elastix B-spline registration of the preop T1
// (moving) to the intraop T1 (fixed) with the given parameter files, then transformix -def all
// for its field, each its own timed process, the field scored against the case's truth.
#include <filesystem>
#include <string>
#include <vector>

#include "case_metrics.h"
#include "core/image_grid.h"
#include "report/registration_report.h"

namespace brainshift::bench {

/// How to run elastix.
struct ElastixOptions {
  std::string elastix = "elastix";          ///< elastix program (looked up on PATH when it has no slash)
  std::string transformix = "transformix";  ///< transformix program (likewise)
  std::vector<std::filesystem::path> parameterFiles;  ///< elastix -p, one per stage, in order (at least one)
  std::filesystem::path movingMask;         ///< elastix -mMask (a preop-grid mask); empty: none
  int threads = 2;                          ///< -threads of both programs, and their OMP_NUM_THREADS
  bool echoCommands = false;                ///< print each command line on stdout before it runs
};

/// What one elastix + transformix run gave.
struct ElastixRun {
  bool ok = false;                  ///< both programs succeeded and the field was read and scored
  std::string status;               ///< "done", or why not (an exit code and where the log is)
  std::string elastixCommand;       ///< the elastix command line (shell-quoted), for the record
  std::string transformixCommand;   ///< the transformix one (empty when elastix failed)
  std::vector<StageTime> stages;    ///< wall time of each program that ran ("elastix", "transformix"), s
  double readSeconds = 0;           ///< reading transformix's field: the benchmark's work, not elastix's, s
  double cpuSeconds = 0;            ///< user + system time of both processes, s
  double peakMb = 0;                ///< the larger peak RSS of the two, MiB
  DisplacementImage field;          ///< transformix's deformationField (T(x) − x on the intraop grid):
                                    ///< a resampling field in brainshift's convention
  CaseMetrics metrics;              ///< `field` scored against the truth (when ok)
};

/// Runs elastix (fixed truth.dir/intraop_t1.nrrd, moving truth.dir/preop_t1.nrrd) into `out`,
/// then transformix on its last TransformParameters file into out/transformix, each program's
/// stdout and stderr in a log beside its output; reads the field and scores it as `method`.
/// A program that fails, a missing field or one that cannot be scored is a status (ok false,
/// the timings so far kept). Throws InputError when a program cannot be started, or no
/// parameter file is given.
ElastixRun runElastix(const CaseTruth& truth, const ElastixOptions& options, const std::filesystem::path& out,
                      const std::string& method);

}  // namespace brainshift::bench
