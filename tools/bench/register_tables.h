#pragma once
// bench_register's tables of the sweep's runs: the progress table on the terminal, the CSV (one
// row per run), and the Markdown table with the peer's ratios to register's default, also
// written into a document between the markers <!-- bench_register:begin --> and
// <!-- bench_register:end -->.
#include <filesystem>
#include <string>
#include <vector>

#include "register_sweep.h"

namespace brainshift::bench {

/// The terminal table's title and column heads.
void printRunHeader(const std::filesystem::path& caseDir, double referenceMm);
/// One run's row of the terminal table (flushed: the runs take minutes).
void printRunRow(const Run& r);

/// CSV text: a header, then one row per run.
std::string sweepCsv(const std::vector<Run>& runs);

/// Markdown text: the table, a note on `extraArgs` when there are any, and the peer's wall-time
/// and error ratios to the kDefaultRun row when both ran (a note on stderr when the peer ran
/// without that row).
std::string sweepMarkdown(const std::vector<Run>& runs, const std::vector<std::string>& extraArgs);

/// Replaces what stands between the bench_register markers in `doc` with `table`. Throws
/// InputError naming the file when the markers are missing.
void replaceDocTable(const std::filesystem::path& doc, const std::string& table);

}  // namespace brainshift::bench
