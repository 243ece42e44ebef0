#pragma once
// Command-line parsing shared by the benchmark programs: CLI11, as the brainshift CLI uses it,
// with the benchmarks' exit codes.
#include <CLI/CLI.hpp>
#include <optional>

namespace brainshift::bench {

/// Exit code of a benchmark given a bad command line.
inline constexpr int kExitUsage = 2;

/// Parses argv into `app`. Returns nothing when the program should go on, or else the code
/// to exit with at once: 0 after --help (printed on stdout), kExitUsage after a bad command
/// line (the message, naming the option, on stderr).
std::optional<int> parseCommandLine(CLI::App& app, int argc, char** argv);

}  // namespace brainshift::bench
