#include <gtest/gtest.h>

#include "cli_run.h"
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "image/image_io.h"

namespace fs = std::filesystem;

namespace {

using brainshift::test::CliRun;
CliRun run(const std::string& args) { return brainshift::test::runCli(args); }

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

namespace {
// Closed box [0,20]×[0,20]×[0,10] as a legacy VTK surface.
void writeBox(const fs::path& p) {
  std::ofstream o(p);
  o << "# vtk DataFile Version 3.0\nSPACE=LPS\nASCII\nDATASET POLYDATA\nPOINTS 8 double\n";
  for (int i = 0; i < 8; ++i) o << 20 * (i & 1) << ' ' << 20 * ((i >> 1) & 1) << ' ' << 10 * ((i >> 2) & 1) << '\n';
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  o << "POLYGONS 12 48\n";
  for (const auto& f : q) o << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << "\n3 " << f[0] << ' ' << f[2] << ' ' << f[3] << '\n';
}

void writeBlockScene(const fs::path& p, double topDisplacementMm) {
  std::ofstream(p) << R"({
    "mesh": {"file": "box.vtu"},
    "materials": [{"labels": [1], "model": "neo-hookean", "E_Pa": 3000, "nu": 0.45}],
    "boundary_conditions": [
      {"type": "fixed", "nodes": {"plane": {"point": [0, 0, 0.01], "normal": [0, 0, -1]}}},
      {"type": "displacement", "displacement_mm": [0, 0, )" << topDisplacementMm << R"(],
       "nodes": {"plane": {"point": [0, 0, 9.99], "normal": [0, 0, 1]}}}
    ]})";
}
}  // namespace

TEST(Cli, SolveWritesResultAndReport) {
  const fs::path d = dir();
  writeBox(d / "box.vtk");
  CliRun r = run("mesh --surface " + (d / "box.vtk").string() + " --size-mm 4 --out " + (d / "box.vtu").string());
  ASSERT_EQ(r.code, 0) << r.out;
  writeBlockScene(d / "scene.json", -1.0);
  r = run("solve --scene " + (d / "scene.json").string() + " --out " + (d / "out").string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Converged"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(d / "out/result.vtu"));
  std::ifstream in(d / "out/solve.json");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("\"status\": \"Converged\""), std::string::npos) << ss.str();
}

TEST(Cli, FailedSolveExitsFourWithReportButNoResult) {
  const fs::path d = dir();
  writeBox(d / "box.vtk");
  ASSERT_EQ(run("mesh --surface " + (d / "box.vtk").string() + " --size-mm 4 --out " + (d / "box.vtu").string()).code, 0);
  writeBlockScene(d / "scene.json", -15.0);  // the top is pushed through the fixed bottom
  const CliRun r = run("solve --scene " + (d / "scene.json").string() + " --out " + (d / "out").string() + " --quiet");
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_FALSE(fs::exists(d / "out/result.vtu"));
  std::ifstream in(d / "out/solve.json");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("InvertedElement"), std::string::npos) << ss.str();
  EXPECT_EQ(ss.str().find("nan"), std::string::npos) << "no NaN in the report";
}

// Newton whose Cholesky factor is predicted above solver.max_factor_gb: exit 4, the report
// says OutOfMemory, no result. A negative limit is a scene error naming the key.
TEST(Cli, NewtonAboveTheFactorLimitExitsFourWithOutOfMemory) {
  const fs::path d = dir();
  writeBox(d / "box.vtk");
  ASSERT_EQ(run("mesh --surface " + (d / "box.vtk").string() + " --size-mm 4 --out " + (d / "box.vtu").string()).code, 0);
  for (const char* limit : {"1e-9", "-1"}) {
    writeBlockScene(d / "scene.json", -1.0);
    std::stringstream scene;
    scene << std::ifstream(d / "scene.json").rdbuf();
    std::string text = scene.str();
    text.insert(text.rfind('}'), std::string(R"(, "solver": {"type": "newton", "max_factor_gb": )") + limit + "}");
    std::ofstream(d / "scene.json") << text;
    const fs::path out = d / (std::string("out") + limit);
    const CliRun r = run("solve --scene " + (d / "scene.json").string() + " --out " + out.string() + " --quiet");
    if (std::string(limit) == "-1") {
      EXPECT_EQ(r.code, 3) << r.out;
      EXPECT_NE(r.out.find("solver.max_factor_gb"), std::string::npos) << r.out;
      continue;
    }
    std::stringstream report;
    report << std::ifstream(out / "solve.json").rdbuf();
    if (report.str().find("CHOLMOD") == std::string::npos && report.str().find("OutOfMemory") == std::string::npos)
      GTEST_SKIP() << "built without CHOLMOD: no factor prediction";
    EXPECT_EQ(r.code, 4) << r.out;
    EXPECT_FALSE(fs::exists(out / "result.vtu"));
    EXPECT_NE(report.str().find("OutOfMemory"), std::string::npos) << report.str();
  }
}

TEST(Cli, BadSceneExitsThreeNamingTheKey) {
  const fs::path d = dir();
  std::ofstream(d / "scene.json") << R"({"mesh": {"file": "nope.vtu"}, "materials": [], "boundary_conditions": []})";
  const CliRun r = run("solve --scene " + (d / "scene.json").string() + " --out " + (d / "out").string());
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("mesh.file"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(Cli, XmlDescribesRegisterForSlicerAndRegisterNeedsEvidence) {
  for (const char* args : {"--xml", "register --xml"}) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 0) << args;
    EXPECT_EQ(r.out.rfind("<?xml", 0), 0u) << r.out;
    for (const char* flag : {"<longflag>preop</longflag>", "<longflag>labels</longflag>",
                             "<longflag>intraop-surface</longflag>", "<longflag>out</longflag>", "</executable>"})
      EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
  // Slicer shows the XML's defaults: they must be the command line's (CLI11 prints "=V").
  const std::string xml = run("register --xml").out, help = run("register --help").out;
  int defaults = 0;
  for (std::size_t at = xml.find("<longflag>"); at != std::string::npos; at = xml.find("<longflag>", at + 1)) {
    const std::size_t b = at + 10, e = xml.find("</longflag>", b), d = xml.find("<default>", e);
    if (d == std::string::npos || d > xml.find("<longflag>", b)) continue;  // no default before the next flag
    const std::string flag = xml.substr(b, e - b);
    const std::string value = xml.substr(d + 9, xml.find("</default>", d) - d - 9);
    const std::size_t h = help.find("--" + flag + " ");
    ASSERT_NE(h, std::string::npos) << flag;
    const std::string line = help.substr(h, help.find('\n', h) - h);
    const std::size_t eq = line.find('=');
    ASSERT_NE(eq, std::string::npos) << line;
    EXPECT_DOUBLE_EQ(std::stod(line.substr(eq + 1)), std::stod(value)) << "--" << flag << ": XML " << value << ", " << line;
    ++defaults;
  }
  EXPECT_GE(defaults, 2);
  const fs::path d = dir();
  const CliRun missing = run("register --out " + (d / "out").string());
  EXPECT_EQ(missing.code, 2) << missing.out;
  EXPECT_NE(missing.out.find("--preop"), std::string::npos) << missing.out;
  // DR's error bound given to Newton is named, not ignored
  const CliRun newton = run("register --out " + (d / "out").string() + " --solver newton --tolerance-mm 0.01");
  EXPECT_EQ(newton.code, 2) << newton.out;
  EXPECT_NE(newton.out.find("--tolerance-mm"), std::string::npos) << newton.out;
  EXPECT_FALSE(fs::exists(d / "out"));
}
