#pragma once
// The first check of every input file: it is there and is a regular file.
#include <filesystem>
#include <string>

namespace brainshift {

/// Why `path` cannot be read as an input file: "" for a regular file; otherwise
/// "file not found: PATH" or "file is not a regular file (a directory, device or pipe): PATH"
/// (e.g. /dev/null, which exists but holds no data to read).
std::string inputFileProblem(const std::filesystem::path& path);

/// Throws InputError "<what> " + inputFileProblem(path) unless the file is regular
/// (what: e.g. "image", "surface").
void requireInputFile(const std::filesystem::path& path, const std::string& what);

}  // namespace brainshift
