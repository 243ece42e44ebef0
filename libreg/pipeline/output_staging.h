#pragma once
// A job's outputs as one unit: written into a hidden staging directory beside the output
// directory, which replaces the output directory in one atomic exchange when the whole job
// succeeded (commit). A failed or killed job leaves the earlier set as it was, and a reader
// never sees two runs mixed.
#include <filesystem>
#include <string>
#include <vector>

namespace brainshift {

class OutputStaging {
 public:
  /// Takes the output directory for this process (`outDir` itself appears only at commit;
  /// its parent is created if needed): locks it
  /// (`.<name>.lock` beside it, released when the process ends, however it ends), removes
  /// staging directories that killed runs left beside it, and creates a fresh one.
  /// `owned`: the names of the files this kind of job writes; at commit, those an earlier run
  /// left and this one does not write are gone, every other file of `outDir` is kept.
  /// Throws InputError when another process holds the lock (a run into the same directory),
  /// OutputError when the directory or its parent cannot be written.
  OutputStaging(const std::filesystem::path& outDir, std::vector<std::string> owned);
  ~OutputStaging();  ///< removes the staging directory unless committed; releases the lock
  OutputStaging(const OutputStaging&) = delete;
  OutputStaging& operator=(const OutputStaging&) = delete;

  /// Path in the staging directory for output file `name` (recorded for commit()).
  std::filesystem::path file(const std::string& name);
  /// The staging directory (for writers that take a directory).
  const std::filesystem::path& directory() const { return dir_; }
  /// Records a file some writer created in the staging directory by itself.
  void adopt(const std::string& name);
  /// Makes the staged files the output directory's: files of `outDir` that are neither
  /// written by this run nor among `owned` are hard-linked into the staging directory, every
  /// file is flushed to disk (fsync), and the staging directory is exchanged with `outDir` in
  /// one rename (renameat2 RENAME_EXCHANGE, the old set then removed; a plain rename when
  /// `outDir` does not exist yet). Returns the final
  /// paths of this run's files. A shell whose working directory is `outDir` keeps the old,
  /// removed directory: `cd` into it again. Throws OutputError.
  std::vector<std::filesystem::path> commit();

 private:
  std::filesystem::path out_, dir_, lock_;
  std::vector<std::string> owned_, names_;
  int lockFd_ = -1;
  bool committed_ = false;
};

}  // namespace brainshift
