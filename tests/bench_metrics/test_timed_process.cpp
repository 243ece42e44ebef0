// tools/bench/timed_process: a child's exit code, its output in the log, OMP_NUM_THREADS set
// for it, a program that cannot be started refused by name; shell lines quote all but plain words.
#include "timed_process.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"

namespace brainshift::bench {
namespace {

namespace fs = std::filesystem;

std::string readText(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

class BenchTimedProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("bench_timed_process_" + std::to_string(getpid()));
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

TEST_F(BenchTimedProcess, ExitCodeAndLog) {
  const fs::path log = dir / "out.log";
  const ProcessRun r = runTimedProcess({"sh", "-c", "echo out; echo err >&2; exit 3"}, 1, log);
  EXPECT_EQ(r.exitCode, 3);
  EXPECT_GE(r.wallSeconds, 0.0);
  EXPECT_GT(r.peakMb, 0.0);
  EXPECT_EQ(readText(log), "out\nerr\n");
}

TEST_F(BenchTimedProcess, SetsOmpNumThreads) {
  const fs::path log = dir / "threads.log";
  EXPECT_EQ(runTimedProcess({"sh", "-c", "echo $OMP_NUM_THREADS"}, 3, log).exitCode, 0);
  EXPECT_EQ(readText(log), "3\n");
}

TEST_F(BenchTimedProcess, ProgramThatCannotStartIsAnInputError) {
  EXPECT_THROW(runTimedProcess({(dir / "no_such_program").string()}, 1), InputError);
}

TEST(BenchShellLine, QuotesAllButPlainWords) {
  EXPECT_EQ(shellLine({"elastix", "-f", "/tmp/a b/x.nrrd", "-threads", "2", "-def", "all"}),
            "elastix -f '/tmp/a b/x.nrrd' -threads 2 -def all");
  EXPECT_EQ(shellLine({"echo", "it's"}), "echo 'it'\\''s'");
}

}  // namespace
}  // namespace brainshift::bench
