#include "core/atomic_write.h"

#include <atomic>
#include <string>
#include <system_error>
#include <unistd.h>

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
  const fs::path tmp = dir / (".partial-" + std::to_string(::getpid()) + "-" +
                              std::to_string(counter++) + "-" + target.filename().string());
  try {
    write(tmp);
    if (!fs::exists(tmp)) throw OutputError("writer produced no file for " + target.string());
    fs::rename(tmp, target);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace brainshift
