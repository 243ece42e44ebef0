#pragma once
// Writers of the registration report: JSON, Slicer tables (.tsv + .schema.tsv), Markdown,
// and the centres of gravity as Slicer point lists. Every file is written atomically.
#include <filesystem>
#include <string>
#include <vector>

#include "report/registration_report.h"
#include "report/tsv_table.h"

namespace brainshift {

/// Per-structure table: COGs (LPS), predicted/observed shift and their difference (LPS and
/// RAS, with magnitudes), Dice, HD95, HD max. Missing values are empty cells.
Table structureTable(const RegistrationReport& report);
/// Per-landmark table: preop, observed and predicted positions (LPS), shift and TRE.
Table landmarkTable(const RegistrationReport& report);
/// Stage name / seconds, ending with a "total" row.
Table timingTable(const RegistrationReport& report);

/// The whole report as JSON (vectors as [x, y, z] LPS, with "_ras" twins for shifts;
/// missing values null). Throws OutputError naming the file.
void writeReportJson(const RegistrationReport& report, const std::filesystem::path& path);
/// A readable Markdown page: summary, structure, landmark and timing tables, figures.
void writeReportMarkdown(const RegistrationReport& report, const std::filesystem::path& path);

/// Files written by writeReport, for the caller to list.
struct ReportFiles {
  std::vector<std::filesystem::path> files;  ///< every file written, in order
};

/// Writes into `dir`: <base>.json, <base>.md, <base>_structures.tsv, <base>_timings.tsv,
/// <base>_landmarks.tsv (with landmarks), each .tsv with its .schema.tsv, and the COGs as
/// cog_preop.mrk.json, cog_predicted.mrk.json, cog_observed.mrk.json (with intraop labels),
/// one markup per file, one control point per structure labelled with its name.
ReportFiles writeReport(const RegistrationReport& report, const std::filesystem::path& dir,
                        const std::string& base = "report");

}  // namespace brainshift
