// tools/bench/elastix_runner: a failing elastix is a status naming its log (no transformix run,
// the elastix stage timed); an elastix that cannot be started, or no parameter file, is refused.
#include "elastix_runner.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/error.h"

namespace brainshift::bench {
namespace {

namespace fs = std::filesystem;

class BenchElastixRunner : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("bench_elastix_runner_" + std::to_string(getpid()));
    fs::create_directories(dir);
    truth.dir = dir / "case";
    options.parameterFiles = {dir / "parameters.txt"};
    options.threads = 1;
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
  CaseTruth truth;
  ElastixOptions options;
};

TEST_F(BenchElastixRunner, FailingElastixIsAStatus) {
  options.elastix = "false";
  const ElastixRun r = runElastix(truth, options, dir / "out", "elastix");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, "exit 1 (log in " + (dir / "out").string() + ")");
  ASSERT_EQ(r.stages.size(), 1u);
  EXPECT_EQ(r.stages[0].name, "elastix");
  EXPECT_TRUE(r.transformixCommand.empty());
  EXPECT_EQ(r.elastixCommand.rfind("false -f '", 0), 0u);
  EXPECT_NE(r.elastixCommand.find(" -p '" + (dir / "parameters.txt").string() + "'"), std::string::npos);
  EXPECT_NE(r.elastixCommand.find(" -threads 1"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "out" / "elastix_stdout.log"));
}

TEST_F(BenchElastixRunner, MissingProgramOrParametersAreRefused) {
  options.elastix = (dir / "no_such_elastix").string();
  EXPECT_THROW(runElastix(truth, options, dir / "out", "elastix"), InputError);
  options.elastix = "false";
  options.parameterFiles.clear();
  EXPECT_THROW(runElastix(truth, options, dir / "out", "elastix"), InputError);
}

}  // namespace
}  // namespace brainshift::bench
