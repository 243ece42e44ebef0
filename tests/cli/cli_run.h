#pragma once
// Runs the brainshift binary (BRAINSHIFT_BIN, set by CMake) and captures its output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace brainshift::test {

struct CliRun {
  int code;         ///< exit code (−1 when killed by a signal)
  std::string out;  ///< stdout and stderr together
};

inline CliRun runCli(const std::string& args) {
  const std::string cmd = std::string(BRAINSHIFT_BIN) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace brainshift::test
