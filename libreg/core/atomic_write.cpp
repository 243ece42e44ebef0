#include "core/atomic_write.h"

#include <unistd.h>

#include <atomic>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.h"

namespace brainshift {

void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path& tmp)>& write) {
  namespace fs = std::filesystem;
  static std::atomic<unsigned> counter{0};
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir))
    throw OutputError("output directory does not exist: " + dir.string() + " (for " +
                      target.string() + ")");
  // A private directory holding the target's own file name: a writer that adds companion
  // files named after it (a detached NRRD header's data file) names them as they will be.
  const fs::path tmpDir = dir / (".partial-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  const fs::path tmp = tmpDir / target.filename();
  std::error_code ec;
  if (!fs::create_directory(tmpDir, ec) || ec)
    throw OutputError("cannot create a temporary directory in " + dir.string() + " (for " + target.string() + ")");
  try {
    write(tmp);
    if (!fs::exists(tmp)) throw OutputError("writer produced no file for " + target.string());
    // Companions first, the file that refers to them last.
    std::vector<fs::path> companions;
    for (const auto& e : fs::directory_iterator(tmpDir))
      if (e.path() != tmp) companions.push_back(e.path());
    for (const auto& c : companions) fs::rename(c, dir / c.filename());
    fs::rename(tmp, target);
    fs::remove(tmpDir, ec);
  } catch (...) {
    fs::remove_all(tmpDir, ec);
    throw;
  }
}

}  // namespace brainshift
