#pragma once
// The report stage alone (`brainshift report`): centres of gravity, observed shifts, Dice,
// Hausdorff and TRE from labelmaps (and a field for landmarks) already on disk.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/image_grid.h"

namespace brainshift {

struct ReportJobInputs {
  std::filesystem::path preopLabels;       ///< preop labelmap
  std::filesystem::path warpedLabels;      ///< warped (predicted) preop labels, e.g. register's warped_labels.nrrd
  std::filesystem::path intraopLabels;     ///< observed intraop labelmap (optional)
  std::filesystem::path field;             ///< resampling field (.h5/.nrrd), needed for landmarks
  std::filesystem::path preopLandmarks;    ///< optional landmark pairs (.mrk.json/.fcsv)
  std::filesystem::path intraopLandmarks;  ///< their intraop positions
};

/// Writes report.{json,md}, report_*.tsv (+ .schema.tsv) and cog_*.mrk.json into `outDir` for
/// every label present in the preop labelmap (except 0), named from `names`. Throws InputError
/// naming the file (landmarks without a field, a label missing from the warped labels, ...).
std::vector<std::filesystem::path> runReportJob(const ReportJobInputs& inputs, const std::map<Label, std::string>& names,
                                                const std::filesystem::path& outDir);

}  // namespace brainshift
