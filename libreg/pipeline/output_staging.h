#pragma once
// A job's outputs are written into a hidden staging directory beside the output directory
// and moved into it only when the whole job succeeded (commit); otherwise the staging
// directory is removed, so a failed job leaves no partial set of outputs.
#include <filesystem>
#include <string>
#include <vector>

namespace brainshift {

class OutputStaging {
 public:
  /// Creates `outDir` if needed and a fresh staging directory inside it. Throws OutputError.
  explicit OutputStaging(const std::filesystem::path& outDir);
  ~OutputStaging();  ///< removes the staging directory (and anything not committed)
  OutputStaging(const OutputStaging&) = delete;
  OutputStaging& operator=(const OutputStaging&) = delete;

  /// Path in the staging directory for output file `name` (recorded for commit()).
  std::filesystem::path file(const std::string& name);
  /// The staging directory (for writers that take a directory).
  const std::filesystem::path& directory() const { return dir_; }
  /// Records a file some writer created in the staging directory by itself.
  void adopt(const std::string& name);
  /// Deletes these files from the output directory (outputs of an earlier run that this
  /// run will not replace, so the directory never mixes two runs).
  void removeStale(const std::vector<std::string>& names);
  /// Moves every recorded file into the output directory (each rename atomic). Returns the final paths.
  std::vector<std::filesystem::path> commit();

 private:
  std::filesystem::path out_, dir_;
  std::vector<std::string> names_;
};

}  // namespace brainshift
