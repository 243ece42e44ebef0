// Disk full while replacing an earlier run: `register` into an --out that holds a complete
// earlier set, on a small tmpfs whose free space is a fraction of one new set. Every run must
// exit 0 (the set fitted: the new set complete) or 5 (an OutputError naming the output), never
// end by a signal (the ITK PNG writer's double free and HDF5's crash in H5Fclose were found
// so), and a failed run must leave the earlier set byte for byte. Mounting a tmpfs needs root
// (CAP_SYS_ADMIN): elsewhere the test is skipped, saying so.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "../cli/cli_run.h"
#include "stability_util.h"

using namespace brainshift;
using namespace brainshift::stability;
namespace fs = std::filesystem;

namespace {

using test::CliRun;
using test::runCli;

// Every file of a directory (name → bytes).
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) m[e.path().filename().string()] = fileBytes(e.path());
  return m;
}

std::uintmax_t bytes(const std::map<std::string, std::string>& set) {
  std::uintmax_t n = 0;
  for (const auto& [name, data] : set) n += data.size();
  return n;
}

// A tmpfs of `size` bytes mounted on `dir` for the scope.
struct Tmpfs {
  fs::path dir;
  bool mounted = false;
  int error = 0;
  Tmpfs(const fs::path& d, std::uintmax_t size) : dir(d) {
    fs::create_directories(dir);
    const std::string options = "size=" + std::to_string(size);
    mounted = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) == 0;
    error = errno;
  }
  ~Tmpfs() {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
  }
};

}  // namespace

TEST(DiskFull, ReplacingARunOnAFullDiskKeepsOneCompleteSet) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  ScratchDir scratch("disk_full");
  const fs::path c = scratch.path / "case";
  const CliRun phantom = runCli("phantom --out " + c.string() + " --spacing 2 --intraop small --truth-mesh-size 6 --no-contact");
  ASSERT_EQ(phantom.code, 0) << phantom.out;
  const auto args = [&](const fs::path& out, const std::string& meshSize) {
    return "register --quiet --mesh-size-mm " + meshSize + " --preop " + (c / "preop_t1.nrrd").string() + " --labels " +
           (c / "preop_labels.nrrd").string() + " --intraop-surface " + (c / "exposed_cortex.vtp").string() +
           " --out " + out.string();
  };
  // The earlier set (10 mm mesh) and what the new run writes (8 mm): every mesh, field and
  // image file differs between them, so a mixed set would show.
  const CliRun oldRun = runCli(args(scratch.path / "old", "10"));
  ASSERT_EQ(oldRun.code, 0) << oldRun.out;
  const CliRun newRun = runCli(args(scratch.path / "new", "8"));
  ASSERT_EQ(newRun.code, 0) << newRun.out;
  const auto oldSet = contents(scratch.path / "old"), newSet = contents(scratch.path / "new");
  ASSERT_GT(newSet.size(), 10u);

  int failed = 0, fitted = 0;
  for (int k = 0; k < 16; ++k) {
    // Free space after the old set, in new sets: from a tenth (every writer can fail) to more
    // than the staged set needs.
    const double fraction = 0.1 + 1.5 * k / 15.0;
    Tmpfs disk(scratch.path / "disk", bytes(oldSet) + static_cast<std::uintmax_t>(fraction * double(bytes(newSet))) + (64u << 10));
    if (!disk.mounted) GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(disk.error);
    const fs::path out = disk.dir / "out";
    fs::create_directories(out);
    for (const auto& [name, data] : oldSet) std::ofstream(out / name, std::ios::binary) << data;
    ASSERT_TRUE(contents(out) == oldSet) << "the earlier set did not fit the disk";

    const CliRun r = runCli(args(out, "8"));
    SCOPED_TRACE("free space " + std::to_string(fraction) + " of a set; exit " + std::to_string(r.code) + ": " + r.out);
    ASSERT_TRUE(r.code == 0 || r.code == 5) << "expected exit 0 or 5 (never a signal, -1)";
    const auto now = contents(out);
    if (r.code == 5) {
      ++failed;
      EXPECT_NE(r.out.find(disk.dir.string()), std::string::npos) << "the message names the output";
      EXPECT_TRUE(now == oldSet) << "a failed run changed the earlier set";
    } else {
      ++fitted;
      ASSERT_EQ(now.size(), newSet.size());
      for (const auto& [name, data] : newSet) {
        ASSERT_TRUE(now.count(name)) << name << " missing";
        // Timings differ between runs (reports, HDF5's object times); the meshes and the
        // NRRD fields do not.
        if (name.find(".vtu") != std::string::npos || name.find(".nrrd") != std::string::npos)
          EXPECT_TRUE(now.at(name) == data) << name << " is not the new run's";
      }
    }
    // Nothing beside --out but its lock: no staging directory of the failed run is left.
    for (const auto& e : fs::directory_iterator(disk.dir)) {
      const std::string n = e.path().filename().string();
      EXPECT_TRUE(n == "out" || n == ".out.lock") << "left beside --out: " << n;
    }
  }
  EXPECT_GT(failed, 0) << "no run met a full disk: the test did not test";
  EXPECT_GT(fitted, 0) << "no run fitted: the successful replacement went untested";
  std::printf("[disk full] %d runs refused with exit 5 and the earlier set kept, %d fitted\n", failed, fitted);
}
