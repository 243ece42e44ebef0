#pragma once
// Write-then-rename, so a failed or interrupted write never leaves a half-written file
// under the final name.
#include <filesystem>
#include <functional>

namespace brainshift {

/// Calls `write(tmp)` with a temporary path in the same directory as `target` whose
/// file name ends with target's full file name (so extension-driven writers such as
/// ITK and VTK pick the same format), then renames it onto `target`. On any exception
/// the temporary is removed and the exception is rethrown; `target` is untouched.
void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path& tmp)>& write);

}  // namespace brainshift
