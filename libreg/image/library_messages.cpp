#include "image/library_messages.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <string>

namespace brainshift {
namespace {
// One capture at a time: file descriptor 2 is the process's.
std::recursive_mutex& captureMutex() {
  static std::recursive_mutex m;
  return m;
}
}  // namespace

LibraryMessages::LibraryMessages() {
  captureMutex().lock();
  const char* tmp = std::getenv("TMPDIR");
  file_ = ::open(tmp && *tmp ? tmp : "/tmp", O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (file_ < 0) return;
  std::fflush(stderr);
  std::cerr.flush();
  saved_ = ::dup(2);
  if (saved_ < 0 || ::dup2(file_, 2) < 0) {
    if (saved_ >= 0) ::close(saved_);
    ::close(file_);
    saved_ = file_ = -1;
  }
}

std::string LibraryMessages::take() {
  if (file_ < 0) return "";
  std::fflush(stderr);
  std::cerr.flush();
  ::dup2(saved_, 2);
  ::close(saved_);
  std::string text;
  char buffer[4096];
  ssize_t n;
  for (off_t at = 0; text.size() < 4096 && (n = ::pread(file_, buffer, sizeof buffer, at)) > 0; at += n)
    text.append(buffer, static_cast<std::size_t>(n));
  ::close(file_);
  saved_ = file_ = -1;
  std::string line;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string l = text.substr(start, end - start);
    start = end + 1;
    if (l.rfind("** ERROR: ", 0) == 0) l.erase(0, 10);
    if (l.find_first_not_of(" \t\r") == std::string::npos) continue;
    line += (line.empty() ? "" : "; ") + l;
  }
  return line;
}

LibraryMessages::~LibraryMessages() {
  take();
  captureMutex().unlock();
}

}  // namespace brainshift
