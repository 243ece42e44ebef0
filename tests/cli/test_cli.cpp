#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "image/image_io.h"

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code;
  std::string out;  // stdout and stderr together
};

CliRun run(const std::string& args) {
  const std::string cmd = std::string(BRAINSHIFT_BIN) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

fs::path dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() / (std::string("brainshift_cli_") + info->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Cli, VersionAndHelp) {
  CliRun r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("brainshift"), std::string::npos);
  for (const char* sub : {"phantom", "mesh"}) {
    r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("--out"), std::string::npos) << sub;
  }
  r = run("--help");
  EXPECT_NE(r.out.find("Exit codes"), std::string::npos);
}

TEST(Cli, UsageErrorsExitTwoAndNameTheOption) {
  CliRun r = run("");
  EXPECT_EQ(r.code, 2);
  r = run("mesh --out x.vtu");
  EXPECT_EQ(r.code, 2);
  r = run("mesh --labels /nonexistent/labels.nrrd --out x.vtu");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("/nonexistent/labels.nrrd"), std::string::npos) << r.out;
  r = run("phantom --out /tmp/x --spacing -1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--spacing"), std::string::npos) << r.out;
  r = run("mesh --labels a --surface b --out c");
  EXPECT_EQ(r.code, 2);
}

TEST(Cli, PhantomThenMeshWritesAMeshAndTheQualityReport) {
  const fs::path d = dir();
  CliRun r = run("phantom --out " + (d / "case").string() + " --spacing 2");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"preop_t1.nrrd", "preop_labels.nrrd", "preop_labels.seg.nrrd", "case.json"})
    EXPECT_TRUE(fs::exists(d / "case" / f)) << f;
  r = run("mesh --labels " + (d / "case/preop_labels.nrrd").string() +
          " --mesh-labels 1,2,3,4 --size-mm 6 --out " + (d / "mesh.vtu").string() +
          " --report " + (d / "q.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("dihedral angle min"), std::string::npos);
  EXPECT_NE(r.out.find("radius-edge"), std::string::npos);
  EXPECT_TRUE(fs::exists(d / "mesh.vtu"));
  EXPECT_TRUE(fs::exists(d / "q.json"));
}

TEST(Cli, BadInputExitsThreeAndWritesNothing) {
  const fs::path d = dir();
  brainshift::ScalarImage img;
  img.geometry.size = {4, 4, 4};
  img.data.assign(64, 1.5f);
  brainshift::writeScalarImage(img, d / "float.nrrd");
  CliRun r = run("mesh --labels " + (d / "float.nrrd").string() + " --out " + (d / "m.vtu").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("pixel type"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "m.vtu"));
  std::ofstream(d / "corrupt.nrrd") << "NRRD0004\ntype: short\n";
  r = run("mesh --labels " + (d / "corrupt.nrrd").string() + " --out " + (d / "m.vtu").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("corrupt.nrrd"), std::string::npos) << r.out;
  brainshift::LabelImage lab;
  lab.geometry.size = {4, 4, 4};
  lab.data.assign(64, 1);
  brainshift::writeLabelImage(lab, d / "labels.nrrd");
  r = run("mesh --labels " + (d / "labels.nrrd").string() + " --mesh-labels 1,7 --out " + (d / "m.vtu").string());
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.out.find("label 7"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "m.vtu"));
}

TEST(Cli, UnwritableOutputExitsFive) {
  const fs::path d = dir();
  brainshift::LabelImage lab;
  lab.geometry.size = {12, 12, 12};
  lab.data.assign(lab.geometry.voxelCount(), 0);
  for (int k = 2; k < 10; ++k)
    for (int j = 2; j < 10; ++j)
      for (int i = 2; i < 10; ++i) lab.data[lab.geometry.linear(i, j, k)] = 1;
  brainshift::writeLabelImage(lab, d / "cube.nrrd");
  const CliRun r = run("mesh --labels " + (d / "cube.nrrd").string() + " --size-mm 3 --out /nonexistent/dir/m.vtu");
  EXPECT_EQ(r.code, 5) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/dir"), std::string::npos) << r.out;
}
