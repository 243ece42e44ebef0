// Inputs that would crash or run without bound if passed on, through the jobs and the CLI: a zero
// labelmap spacing, a huge thread count, mesh sizes predicting too many tets, an explicit
// duration beyond the step budget, an unreachable DR tolerance, a NaN mesh size, repeated
// scene keys. Each is refused up front (exit 3) naming the file, key or option; the output
// directory gets nothing.
#include <gtest/gtest.h>

#include "../cli/cli_run.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "fem/box_mesh.h"
#include "image/image_io.h"
#include "mesh/mesh_io.h"
#include "pipeline/scene.h"
#include "pipeline/solve_job.h"
#include "stability_fixtures.h"
#include "stability_util.h"

using namespace brainshift;
using namespace brainshift::stability;
namespace fs = std::filesystem;

namespace {

using test::CliRun;
using test::runCli;

// `labels` as a raw NRRD whose space directions are all zero vectors (spacing 0, 0, 0).
void writeZeroSpacingNrrd(const LabelImage& labels, const fs::path& path) {
  std::ofstream f(path, std::ios::binary);
  const auto& n = labels.geometry.size;
  f << "NRRD0004\ntype: unsigned short\ndimension: 3\nspace: left-posterior-superior\nsizes: " << n[0] << " "
    << n[1] << " " << n[2]
    << "\nspace directions: (0,0,0) (0,0,0) (0,0,0)\nkinds: domain domain domain\nendian: little\n"
       "encoding: raw\nspace origin: (0,0,0)\n\n";
  f.write(reinterpret_cast<const char*>(labels.data.data()), static_cast<std::streamsize>(labels.data.size() * sizeof(Label)));
}

// A labelmap scene on `labelmap`: the cube scene's loads on a CGAL mesh of it.
nlohmann::json labelmapScene(const fs::path& dir, const std::string& labelmap) {
  nlohmann::json j = cubeScene(dir);
  j["mesh"] = {{"labelmap", labelmap}, {"size_mm", 8}};
  j["materials"][0]["labels"] = {1, 2, 3, 4};
  return j;
}

// Expects the CLI to exit 3 with every fragment in its output.
void expectExit3(const CliRun& r, const std::vector<std::string>& fragments) {
  EXPECT_EQ(r.code, 3) << r.out;
  for (const auto& s : fragments) EXPECT_NE(r.out.find(s), std::string::npos) << r.out;
}

}  // namespace

// A labelmap with spacing (0, 0, 0) crashes CGAL's image wrapper (SIGSEGV) if it reaches it.
TEST(InputLimits, ZeroSpacingLabelmapIsRefusedNamingTheFile) {
  const ScratchDir scratch("zero_spacing");
  const fs::path& dir = scratch.path;
  fs::create_directories(dir);
  writeZeroSpacingNrrd(slabLabels(), dir / "zero.nrrd");
  const fs::path out = dir / "out";
  const CliRun solve =
      runCli("solve --quiet --scene " + writeScene(labelmapScene(dir, "zero.nrrd"), dir).string() + " --out " + out.string());
  expectExit3(solve, {"zero.nrrd: voxel spacing (0, 0, 0)"});
  EXPECT_TRUE(filesIn(out).empty());
  const CliRun mesh = runCli("mesh --labels " + (dir / "zero.nrrd").string() + " --out " + (dir / "m.vtu").string());
  expectExit3(mesh, {"zero.nrrd: voxel spacing (0, 0, 0)"});
  EXPECT_FALSE(fs::exists(dir / "m.vtu"));
}

// "threads": 100000 crashes libgomp (SIGSEGV) if it reaches it.
TEST(InputLimits, HugeThreadCountIsRefusedNamingTheKey) {
  const ScratchDir scratch("threads");
  const fs::path& dir = scratch.path;
  nlohmann::json j = cubeScene(dir);
  j["solver"]["threads"] = 100000;
  const fs::path out = dir / "out";
  expectExit3(runCli("solve --quiet --scene " + writeScene(j, dir).string() + " --out " + out.string()),
              {"solver.threads: thread count 100000 is outside 0..256"});
  EXPECT_TRUE(filesIn(out).empty());
}

// Sizes predicting more than 2e7 tets are refused before CGAL runs, naming the scene key.
TEST(InputLimits, TinyMeshSizesAreRefusedNamingTheKey) {
  const ScratchDir scratch("mesh_size");
  const fs::path& dir = scratch.path;
  fs::create_directories(dir);
  writeLabelImage(slabLabels(), dir / "slabs.nrrd");
  nlohmann::json j = labelmapScene(dir, "slabs.nrrd");
  j["mesh"]["size_mm"] = 0.1;
  const fs::path out = dir / "out";
  expectExit3(runCli("solve --quiet --scene " + writeScene(j, dir).string() + " --out " + out.string()),
              {"scene.json: mesh.size_mm: cell size 0.1 mm predicts about", "above the limit of 2e+07"});
  j = labelmapScene(dir, "slabs.nrrd");
  j["mesh"]["label_size_mm"] = {{"3", 0.001}};
  expectExit3(runCli("solve --quiet --scene " + writeScene(j, dir).string() + " --out " + out.string()),
              {"scene.json: mesh.label_size_mm (label 3): cell size 0.001 mm"});
  j = labelmapScene(dir, "slabs.nrrd");
  j["mesh"]["refine"] = {{{"centre_lps_mm", {20, 20, 20}}, {"radius_mm", 10}, {"size_mm", 0.01}}};
  expectExit3(runCli("solve --quiet --scene " + writeScene(j, dir).string() + " --out " + out.string()),
              {"scene.json: mesh.refine (a refinement ball's size_mm): cell size 0.01 mm"});
  EXPECT_TRUE(filesIn(out).empty());
}

// An explicit duration of 1e308 s would step until the 1e8-step budget runs out.
TEST(InputLimits, ExplicitDurationBeyondTheBudgetIsRefusedNamingTheKey) {
  const ScratchDir scratch("duration");
  const fs::path& dir = scratch.path;
  nlohmann::json j = cubeScene(dir);
  j["solver"] = {{"type", "explicit"}, {"duration_s", 1e308}, {"threads", 1}};
  const fs::path out = dir / "out";
  expectExit3(runCli("solve --quiet --scene " + writeScene(j, dir).string() + " --out " + out.string()),
              {"solver.duration_s", "step budget of 100000000"});
  j["solver"] = {{"type", "explicit"}, {"duration_s", 0.05}, {"max_iterations", 10}, {"threads", 1}};
  expectExit3(runCli("solve --quiet --scene " + writeScene(j, dir).string() + " --out " + out.string()),
              {"solver.duration_s", "step budget of 10 "});
  EXPECT_TRUE(filesIn(out).empty());
}

// A DR tolerance of 1e-300 mm can never be reached: refused naming the key.
TEST(InputLimits, UnreachableToleranceIsRefusedNamingTheKey) {
  const ScratchDir scratch("tolerance");
  const fs::path& dir = scratch.path;
  nlohmann::json j = cubeScene(dir);
  j["solver"]["tolerance_mm"] = 1e-300;
  const fs::path out = dir / "out";
  expectExit3(runCli("solve --quiet --scene " + writeScene(j, dir).string() + " --out " + out.string()),
              {"scene.json: solver.tolerance_mm: 1e-300 mm is below the smallest reachable tolerance"});
  EXPECT_TRUE(filesIn(out).empty());
  j["solver"]["tolerance_mm"] = 1e-7;  // above 1e-9 × the cube's 17.3 mm extent: accepted
  EXPECT_NO_THROW(runSolveJob(parseScene(j.dump(), dir / "scene.json"), out, false));
}

// Repeated keys (nlohmann keeps the last) and 1e400 (nlohmann throws out_of_range) are input errors.
TEST(InputLimits, RepeatedKeysAndOverflowingNumbersExitThree) {
  const ScratchDir scratch("json");
  const fs::path& dir = scratch.path;
  std::string text = cubeScene(dir).dump();
  const fs::path out = dir / "out";
  std::string twice = text;
  twice.insert(twice.rfind('}'), R"(, "solver": {"type": "newton"})");
  expectExit3(runCli("solve --quiet --scene " + writeSceneText(twice, dir).string() + " --out " + out.string()),
              {"scene.json: solver: key given twice"});
  std::string overflow = text;
  overflow.replace(overflow.find("0.01"), 4, "1e400");
  expectExit3(runCli("solve --quiet --scene " + writeSceneText(overflow, dir).string() + " --out " + out.string()),
              {"scene.json: solver.tolerance_mm: ", "1e400"});
  EXPECT_TRUE(filesIn(out).empty());
}

// The register command names its own options: --mesh-size-mm (not the mesher's --size-mm),
// --label-size, --tolerance-mm.
TEST(InputLimits, RegisterNamesItsOwnOptions) {
  const ScratchDir scratch("register");
  const fs::path& dir = scratch.path;
  fs::create_directories(dir);
  const LabelImage labels = slabLabels();
  writeLabelImage(labels, dir / "labels.nrrd");
  ScalarImage t1;
  t1.geometry = labels.geometry;
  t1.data.assign(labels.data.begin(), labels.data.end());
  writeScalarImage(t1, dir / "t1.nrrd");
  {
    std::ofstream f(dir / "nodes.txt");
    for (int i = 0; i < 5; ++i) f << i << " 0 0 0\n";
  }
  const fs::path out = dir / "out";
  const std::string base = "register --quiet --no-figures --preop " + (dir / "t1.nrrd").string() + " --labels " +
                           (dir / "labels.nrrd").string() + " --node-displacements " + (dir / "nodes.txt").string() +
                           " --out " + out.string();
  expectExit3(runCli(base + " --mesh-size-mm nan"), {"--mesh-size-mm (scene model.mesh_size_mm): must be finite and > 0"});
  expectExit3(runCli(base + " --mesh-size-mm 0.1"), {"--mesh-size-mm (scene model.mesh_size_mm): cell size 0.1 mm predicts"});
  expectExit3(runCli(base + " --mesh-size-mm 8 --label-size 3:0.001"),
              {"--label-size (scene model.label_size_mm) (label 3): cell size 0.001 mm"});
  // The limit is the user's: lowered by --max-tets, an ordinary size is refused, naming the flag.
  expectExit3(runCli(base + " --mesh-size-mm 8 --max-tets 10"),
              {"above the limit of 10", "raise the limit with --max-tets (scene model.max_tets)"});
  expectExit3(runCli(base + " --mesh-size-mm 8 --tolerance-mm 1e-300"),
              {"--tolerance-mm (scene model.tolerance_mm): 1e-300 mm is below the smallest reachable tolerance"});
  EXPECT_TRUE(filesIn(out).empty());
}
