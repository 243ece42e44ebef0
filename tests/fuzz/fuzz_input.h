#pragma once
// Shared by the libFuzzer harnesses: the fuzzer's bytes as an input file, and the contract a
// reader must keep on any bytes. A reader either returns data that passes the caller's
// checks or throws InputError naming the file; anything else (another exception, a crash,
// a leak, undefined behaviour) is a finding. Findings abort, so libFuzzer saves the input.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/error.h"

namespace brainshift::fuzz {

/// The bytes as a file named `input<extension>` in a private directory, removed on scope exit.
class InputFile {
 public:
  InputFile(const uint8_t* data, size_t size, const std::string& extension) {
    // One directory per process, removed when the fuzzer exits.
    static const struct Dir {
      std::filesystem::path path;
      Dir() {
        const char* tmp = std::getenv("TMPDIR");
        path = std::filesystem::path(tmp ? tmp : "/tmp") / ("brainshift-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(path);
      }
      ~Dir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
      }
    } dir;
    path_ = dir.path / ("input" + extension);
    std::ofstream(path_, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  ~InputFile() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

/// A broken contract: print why and abort (libFuzzer records the input as a crash).
[[noreturn]] inline void finding(const std::string& why) {
  std::fprintf(stderr, "brainshift fuzz finding: %s\n", why.c_str());
  std::abort();
}

/// Whether the bytes begin with `prefix`.
inline bool startsWith(const uint8_t* data, size_t size, std::string_view prefix) {
  return size >= prefix.size() && std::string_view(reinterpret_cast<const char*>(data), prefix.size()) == prefix;
}

/// Runs `read`; an InputError must name `named` (the file or the source), any other
/// exception is a finding.
template <class Read>
void expectReadOrInputError(Read&& read, const std::string& named) {
  try {
    read();
  } catch (const InputError& e) {
    if (std::string(e.what()).find(named) == std::string::npos)
      finding("InputError does not name " + named + ": " + e.what());
  } catch (const std::exception& e) {
    finding(std::string("exception other than InputError: ") + e.what());
  } catch (...) {
    finding("non-standard exception");
  }
}

}  // namespace brainshift::fuzz
