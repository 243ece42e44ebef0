#pragma once
// Write-then-rename, so a failed or interrupted write never leaves a half-written file
// under the final name.
#include <filesystem>
#include <functional>

namespace brainshift {

/// Calls `write(tmp)` with `tmp` = a fresh hidden directory beside `target` (`.partial-*`)
/// / target's file name (so extension-driven writers such as ITK and VTK pick the same
/// format), then renames what the writer produced into target's directory: the files it
/// added beside `tmp` (e.g. a detached NRRD header's data file, which keeps its final name)
/// first, `tmp` onto `target` last. On any exception the temporary directory is removed and
/// the exception is rethrown; `target` is untouched. Throws OutputError.
void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path& tmp)>& write);

}  // namespace brainshift
