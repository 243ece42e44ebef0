#include "core/memory_file.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "core/atomic_write.h"
#include "core/error.h"

namespace brainshift {

std::string writeInMemory(const std::filesystem::path& target, const std::function<void(const std::string& name)>& write) {
  const int fd = ::memfd_create("brainshift-output", MFD_CLOEXEC);
  if (fd < 0) throw OutputError(target.string() + ": cannot make an in-memory file: " + std::strerror(errno));
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } closeAtExit{fd};
  write("/proc/self/fd/" + std::to_string(fd));
  std::string bytes;
  char buffer[1 << 16];
  ssize_t n;
  for (off_t at = 0; (n = ::pread(fd, buffer, sizeof buffer, at)) > 0; at += n) bytes.append(buffer, std::size_t(n));
  return bytes;
}

void writeBytesAtomically(const std::filesystem::path& target, const std::string& bytes) {
  writeAtomically(target, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw OutputError(target.string() + ": write failed (disk full?)");
  });
}

}  // namespace brainshift
