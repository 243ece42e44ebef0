#pragma once
// Error types shared by every layer. Bad input is an exception naming the file, key or
// option at fault; numerical outcomes are returned statuses, never exceptions.
#include <stdexcept>
#include <string>

namespace brainshift {

/// Input that cannot be used: missing/corrupt file, wrong pixel type, bad key or option.
/// The message must name the file, key or option.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// An output could not be written (permissions, disk full, unsupported extension).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Process exit codes of the `brainshift` CLI (documented in README.md).
enum ExitCode : int {
  kExitOk = 0,            ///< success
  kExitInternal = 1,      ///< unexpected internal error (a bug: please report)
  kExitUsage = 2,         ///< bad command line: unknown option, missing or invalid value
  kExitInput = 3,         ///< unusable input file or value (InputError)
  kExitNumerical = 4,     ///< a computation finished with a failure status (e.g. inverted tets)
  kExitOutput = 5,        ///< an output could not be written (OutputError)
};

}  // namespace brainshift
