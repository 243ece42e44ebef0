#pragma once
// The registration scene (JSON) read by `brainshift register --scene S`; docs/register.md
// is the reference. Relative paths are resolved against the scene file's directory.
#include <filesystem>

#include "pipeline/register_job.h"

namespace brainshift {

struct RegistrationScene {
  RegistrationInputs inputs;    ///< files
  RegistrationOptions options;  ///< model and output choices
};

/// Reads and validates a registration scene; every error names the file and key
/// (unknown key, wrong type, missing file, non-positive size or tolerance).
RegistrationScene readRegistrationScene(const std::filesystem::path& path);

}  // namespace brainshift
