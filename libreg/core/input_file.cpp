#include "core/input_file.h"

#include <system_error>

#include "core/error.h"

namespace brainshift {

std::string inputFileProblem(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (std::filesystem::is_regular_file(st)) return "";
  if (!std::filesystem::exists(st)) return "file not found: " + path.string();
  return "file is not a regular file (a directory, device or pipe): " + path.string();
}

void requireInputFile(const std::filesystem::path& path, const std::string& what) {
  const std::string problem = inputFileProblem(path);
  if (!problem.empty()) throw InputError(what + " " + problem);
}

}  // namespace brainshift
