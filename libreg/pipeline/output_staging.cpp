#include "pipeline/output_staging.h"

#include <unistd.h>

#include <algorithm>
#include <system_error>

#include "core/error.h"

namespace brainshift {

namespace fs = std::filesystem;

OutputStaging::OutputStaging(const fs::path& outDir) : out_(outDir) {
  std::error_code ec;
  fs::create_directories(out_, ec);
  if (ec || !fs::is_directory(out_)) throw OutputError(out_.string() + ": cannot create the output directory");
  dir_ = out_ / (".staging-" + std::to_string(::getpid()));
  fs::remove_all(dir_, ec);
  if (!fs::create_directory(dir_, ec) || ec) throw OutputError(dir_.string() + ": cannot create the staging directory");
}

OutputStaging::~OutputStaging() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

fs::path OutputStaging::file(const std::string& name) {
  adopt(name);
  return dir_ / name;
}

void OutputStaging::adopt(const std::string& name) {
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
}

void OutputStaging::removeStale(const std::vector<std::string>& names) {
  for (const auto& n : names) {
    std::error_code ec;
    fs::remove(out_ / n, ec);
    if (ec) throw OutputError((out_ / n).string() + ": cannot remove the stale output: " + ec.message());
  }
}

std::vector<fs::path> OutputStaging::commit() {
  std::vector<fs::path> done;
  for (const auto& n : names_) {
    std::error_code ec;
    if (!fs::exists(dir_ / n)) continue;  // optional output not produced
    fs::rename(dir_ / n, out_ / n, ec);
    if (ec) throw OutputError((out_ / n).string() + ": cannot move the output into place: " + ec.message());
    done.push_back(out_ / n);
  }
  return done;
}

}  // namespace brainshift
