#include "pipeline/output_staging.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <system_error>

#include "core/error.h"

namespace brainshift {

namespace fs = std::filesystem;

namespace {
// Absolute, normalised, without a trailing separator ("out/" and "out" are one directory);
// a symbolic link to a directory stands for that directory (the link itself stays).
fs::path normalised(const fs::path& p) {
  fs::path a = fs::absolute(p).lexically_normal();
  if (a.filename().empty()) a = a.parent_path();
  std::error_code ec;
  if (fs::is_symlink(a, ec) && fs::is_directory(a, ec)) a = fs::canonical(a, ec);
  return a;
}

std::string why() { return std::strerror(errno); }

// Flushes a file's (or a directory's entries') data to disk.
void flushToDisk(const fs::path& p, bool directory) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_CLOEXEC | (directory ? O_DIRECTORY : 0));
  if (fd < 0) throw OutputError(p.string() + ": cannot open to flush it to disk: " + why());
  const int rc = ::fsync(fd);
  const std::string err = rc != 0 ? why() : "";
  ::close(fd);
  if (rc != 0) throw OutputError(p.string() + ": cannot flush to disk: " + err);
}

// Recreates entry `from` at `to` without copying data: files hard-linked, directories
// recreated with their contents linked, symbolic links copied as links.
void linkEntry(const fs::path& from, const fs::path& to) {
  const fs::file_status st = fs::symlink_status(from);
  if (fs::is_symlink(st)) {
    fs::copy_symlink(from, to);
  } else if (fs::is_directory(st)) {
    fs::create_directory(to);
    for (const auto& e : fs::directory_iterator(from)) linkEntry(e.path(), to / e.path().filename());
  } else {
    fs::create_hard_link(from, to);
  }
}

bool startsWith(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }
}  // namespace

OutputStaging::OutputStaging(const fs::path& outDir, std::vector<std::string> owned)
    : out_(normalised(outDir)), owned_(std::move(owned)) {
  std::error_code ec;
  const fs::path parent = out_.parent_path();
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent))
    throw OutputError(parent.string() + ": cannot create the output directory's parent");
  if (fs::exists(out_) && !fs::is_directory(out_)) throw OutputError(out_.string() + ": exists and is not a directory");
  const std::string base = out_.filename().string();
  lock_ = parent / ("." + base + ".lock");
  lockFd_ = ::open(lock_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lockFd_ < 0)
    throw OutputError(lock_.string() + ": cannot create the output directory's lock file (the directory's parent must "
                      "be writable): " + why());
  if (::flock(lockFd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(lockFd_);
    lockFd_ = -1;
    if (e == EWOULDBLOCK)
      throw InputError(out_.string() + ": another brainshift run is writing into this output directory (it holds " +
                       lock_.string() + "); wait for it or choose another --out");
    throw OutputError(lock_.string() + ": cannot lock: " + std::strerror(e));
  }
  // With the lock held no live run uses a staging directory of out_: any left is a killed
  // run's (its new set before the exchange, or the old set after it).
  const std::string prefix = "." + base + ".staging-";
  for (const auto& e : fs::directory_iterator(parent, ec))
    if (startsWith(e.path().filename().string(), prefix)) fs::remove_all(e.path(), ec);
  for (const auto& e : fs::directory_iterator(out_, ec))  // the earlier layout kept them inside
    if (startsWith(e.path().filename().string(), ".staging-")) fs::remove_all(e.path(), ec);
  dir_ = parent / (prefix + std::to_string(::getpid()));
  if (!fs::create_directory(dir_, ec) || ec)
    throw OutputError(dir_.string() + ": cannot create the staging directory (the output directory's parent must be "
                      "writable)");
}

OutputStaging::~OutputStaging() {
  std::error_code ec;
  if (!dir_.empty()) fs::remove_all(dir_, ec);  // uncommitted outputs, or the old set after a commit
  if (lockFd_ >= 0) ::close(lockFd_);           // releases the lock
}

fs::path OutputStaging::file(const std::string& name) {
  adopt(name);
  return dir_ / name;
}

void OutputStaging::adopt(const std::string& name) {
  if (std::find(names_.begin(), names_.end(), name) == names_.end()) names_.push_back(name);
}

std::vector<fs::path> OutputStaging::commit() {
  if (committed_) throw OutputError(out_.string() + ": outputs already committed");
  auto listed = [](const std::vector<std::string>& v, const std::string& n) {
    return std::find(v.begin(), v.end(), n) != v.end();
  };
  const bool replace = fs::exists(out_);
  try {
    // What other programs (or other kinds of job) put in out_ stays.
    if (replace)
      for (const auto& e : fs::directory_iterator(out_)) {
        const std::string n = e.path().filename().string();
        if (listed(names_, n) || listed(owned_, n) || startsWith(n, ".staging-")) continue;
        linkEntry(e.path(), dir_ / n);
      }
  } catch (const fs::filesystem_error& e) {
    throw OutputError(out_.string() + ": cannot keep the directory's other files: " + e.what());
  }
  std::vector<fs::path> done;
  for (const auto& n : names_) {
    if (!fs::exists(dir_ / n)) continue;  // optional output not produced
    flushToDisk(dir_ / n, fs::is_directory(dir_ / n));
    done.push_back(out_ / n);
  }
  flushToDisk(dir_, true);
  if (!replace) {
    if (::rename(dir_.c_str(), out_.c_str()) != 0)
      throw OutputError(out_.string() + ": cannot put the outputs in place: " + why());
    dir_.clear();
  } else if (::renameat2(AT_FDCWD, dir_.c_str(), AT_FDCWD, out_.c_str(), RENAME_EXCHANGE) != 0) {
    if (errno != EINVAL && errno != ENOSYS)
      throw OutputError(out_.string() + ": cannot put the new outputs in place: " + why());
    // A file system without exchange: two renames, between which out_ is briefly absent
    // (never mixed).
    const fs::path old = dir_.string() + ".old";
    if (::rename(out_.c_str(), old.c_str()) != 0)
      throw OutputError(out_.string() + ": cannot put the new outputs in place: " + why());
    if (::rename(dir_.c_str(), out_.c_str()) != 0) {
      const std::string err = why();
      ::rename(old.c_str(), out_.c_str());  // the old set back
      throw OutputError(out_.string() + ": cannot put the new outputs in place: " + err);
    }
    dir_ = old;
  }
  committed_ = true;
  flushToDisk(out_.parent_path(), true);
  std::error_code ec;
  if (!dir_.empty()) fs::remove_all(dir_, ec);  // the old set
  dir_.clear();
  return done;
}

}  // namespace brainshift
