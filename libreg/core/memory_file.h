#pragma once
// Output through memory, for library writers whose failure paths are unsafe: ITK 5.2's PNG
// writer frees a buffer twice when a write fails on a full disk. Such a writer writes into an
// in-memory file (memfd), which no disk can make fail; its bytes then go to the target by a
// plain write whose errors are ours to report. (HDF5 resolves a file name with realpath, which
// an in-memory file's /proc/self/fd name does not survive: .h5 files are built with HDF5's
// own in-memory driver instead, warp/h5_transform_image.h.)
#include <filesystem>
#include <functional>
#include <string>

namespace brainshift {

/// Calls `write(name)` with `name` a path of a fresh in-memory file and returns the bytes the
/// writer put there. Throws OutputError naming `target` when no in-memory file can be made.
std::string writeInMemory(const std::filesystem::path& target, const std::function<void(const std::string& name)>& write);

/// Writes `bytes` to `target` atomically (writeAtomically); a short write (disk full) is an
/// OutputError naming `target`.
void writeBytesAtomically(const std::filesystem::path& target, const std::string& bytes);

}  // namespace brainshift
