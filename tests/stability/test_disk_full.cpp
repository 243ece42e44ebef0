// A full disk while replacing a previous run: `register` writes its outputs concurrently, and
// every writer may fail at once. Each run must exit 5 naming the file it could not write (or
// succeed when the new set happens to fit), never abort; the old set stays whole. The file
// system is a small tmpfs mounted for the test (needs root; skipped where mount is refused).
#include <gtest/gtest.h>
#include <sys/mount.h>

#include "../cli/cli_run.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "stability_util.h"

using namespace brainshift;
using namespace brainshift::stability;
namespace fs = std::filesystem;

namespace {

std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    m[e.path().filename().string()] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  return m;
}

std::uintmax_t bytesIn(const fs::path& dir) {
  std::uintmax_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += fs::file_size(e.path());
  return n;
}

}  // namespace

TEST(DiskFull, ConcurrentWritersFailingAtOnceExitFiveAndKeepTheOldSet) {
  ScratchDir scratch("disk_full");
  const fs::path c = scratch.path / "case", mnt = scratch.path / "small";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=64m") != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (" << std::strerror(errno) << "): needs root";
  ::umount(mnt.c_str());
  ASSERT_EQ(test::runCli("phantom --out " + c.string() + " --spacing 2 --intraop small --truth-mesh-size 6 --no-contact").code, 0);
  auto run = [&](const fs::path& out) {
    return test::runCli("register --quiet --mesh-size-mm 8 --preop " + (c / "preop_t1.nrrd").string() + " --labels " +
                        (c / "preop_labels.nrrd").string() + " --intraop-surface " + (c / "exposed_cortex.vtp").string() +
                        " --intraop-labels " + (c / "intraop_labels.nrrd").string() + " --out " + out.string());
  };
  const fs::path reference = scratch.path / "reference";
  ASSERT_EQ(run(reference).code, 0);
  const std::uintmax_t set = bytesIn(reference);
  // Room for the old set plus a part of the new one: the new set's writers run out of space
  // at different moments (figures, fields, images written concurrently).
  int refused = 0;
  for (int round = 0; round < 4; ++round)
    for (const double part : {0.1, 0.3, 0.5, 0.7}) {
      SCOPED_TRACE("round " + std::to_string(round) + ", room for " + std::to_string(part) + " of a new set");
      const std::uintmax_t size = set + static_cast<std::uintmax_t>(part * static_cast<double>(set));
      ASSERT_EQ(::mount("tmpfs", mnt.c_str(), "tmpfs", 0, ("size=" + std::to_string(size)).c_str()), 0);
      const fs::path out = mnt / "out";
      fs::copy(reference, out);
      const auto before = contents(out);
      const test::CliRun r = run(out);
      EXPECT_TRUE(r.code == 5 || r.code == 0) << "exit " << r.code << ": " << r.out;
      if (r.code == 5) {
        ++refused;
        EXPECT_NE(r.out.find("output error: "), std::string::npos) << r.out;
        EXPECT_EQ(contents(out), before) << "the old set changed";
      }
      ASSERT_EQ(::umount(mnt.c_str()), 0);
    }
  EXPECT_GT(refused, 0) << "no run met a full disk: the test did not probe it";
}
