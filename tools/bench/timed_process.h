#pragma once
// Child processes of the benchmarks, timed: wall time, CPU time and peak memory of one run
// (posix_spawn + wait4), and the process's own CPU time.
#include <filesystem>
#include <string>
#include <vector>

namespace brainshift::bench {

/// One finished child process.
struct ProcessRun {
  int exitCode = 0;        ///< its exit status; 128 when a signal ended it
  double wallSeconds = 0;  ///< spawn to exit, wall, s
  double cpuSeconds = 0;   ///< user + system of the child (all its threads), s
  double peakMb = 0;       ///< its peak resident set size, MiB
};

/// Runs argv (argv[0] looked up on PATH when it has no slash) with OMP_NUM_THREADS = threads
/// and waits for it. Its stdout and stderr go to `log` (created or truncated); with no log,
/// stdout goes to /dev/null and stderr is this process's. Throws InputError naming argv[0] when
/// it cannot be started (not installed, or not on PATH).
ProcessRun runTimedProcess(const std::vector<std::string>& argv, int threads, const std::filesystem::path& log = {});

/// argv as one shell line for the record: each argument other than a plain word (letters,
/// digits, '-', '_': flags, numbers, `all`) in single quotes.
std::string shellLine(const std::vector<std::string>& argv);

/// User + system CPU time of this process so far, all threads, s.
double processCpuSeconds();

}  // namespace brainshift::bench
