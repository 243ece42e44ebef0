// Failure modes through the jobs that write an output directory (`brainshift solve`,
// runSolveJob, runRegistration, the mesher): a failed solve leaves only solve.json with its
// status; bad input (conflicting or missing constraints, NaN/Inf images) is an InputError
// naming the key or file, and the output directory gets nothing.
#include <gtest/gtest.h>

#include <tuple>

#include "../cli/cli_run.h"
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "image/image_io.h"
#include "mesh/image_mesher.h"
#include "mesh/mesh_io.h"
#include "pipeline/register_job.h"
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

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// Expects `f` to throw an InputError whose message contains every fragment.
template <class F>
void expectInputError(F&& f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    for (const auto& s : fragments) EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what();
  }
}

ScalarImage imageLike(const LabelImage& l) {
  ScalarImage s;
  s.geometry = l.geometry;
  s.data.assign(l.data.begin(), l.data.end());
  for (auto& v : s.data) v = 100 * v + 50;
  return s;
}

}  // namespace

// A solve that stops with a failure status (DR step budget exhausted; a node pulled out
// through the fixed surface inverts an element) writes solve.json with the status — and
// the inverted element's id and position — and nothing else; the CLI exits 4.
TEST(FailedSolve, OnlyTheReportIsWritten) {
  const ScratchDir scratch("failed_solve");
  const fs::path& dir = scratch.path;
  nlohmann::json j = cubeScene(dir);
  j["solver"]["max_iterations"] = 20;
  const fs::path out = dir / "out_budget";
  const SolveJobReport r = runSolveJob(parseScene(j.dump(), dir / "scene.json"), out, false);
  EXPECT_EQ(r.solve.status, SolveStatus::MaxIterations) << r.solve.message;
  EXPECT_EQ(filesIn(out), std::set<std::string>{"solve.json"});
  nlohmann::json rep = readJson(out / "solve.json");
  EXPECT_EQ(rep["status"], "MaxIterations");
  EXPECT_EQ(rep["converged"], false);
  EXPECT_TRUE(std::isfinite(rep["max_displacement_mm"].get<double>()));

  // interior node (2,2,2) of the 5³ grid pulled 9 mm along x, whole surface fixed
  j = cubeScene(dir);
  j["boundary_conditions"] = nlohmann::json::parse(R"([
    {"type": "fixed", "nodes": {"all_of": [{"surface": [1, 0]}]}},
    {"type": "displacement", "displacement_mm": [9, 0, 0], "nodes": {"sphere": {"centre": [5, 5, 5], "radius_mm": 0.1}}}
  ])");
  const fs::path outInv = dir / "out_inverted";
  const CliRun cli = runCli("solve --quiet --scene " + writeScene(j, dir).string() + " --out " + outInv.string());
  EXPECT_EQ(cli.code, 4) << cli.out;
  EXPECT_NE(cli.out.find("InvertedElement"), std::string::npos) << cli.out;
  EXPECT_EQ(filesIn(outInv), std::set<std::string>{"solve.json"});
  rep = readJson(outInv / "solve.json");
  EXPECT_EQ(rep["status"], "InvertedElement");
  ASSERT_TRUE(rep.contains("inverted_element")) << rep.dump();
  EXPECT_GE(rep["inverted_element"]["id"].get<int>(), 0);
  const auto c = rep["inverted_element"]["reference_centroid_lps_mm"];
  // on the pulled node's path from (5, 5, 5) to (14, 5, 5), inside the cube
  EXPECT_NEAR(c[1].get<double>(), 5.0, 2.5);
  EXPECT_NEAR(c[2].get<double>(), 5.0, 2.5);
  EXPECT_GT(c[0].get<double>(), 4.0);
  EXPECT_GT(rep["min_J"].get<double>(), 0.0);  // the returned state is the last uninverted one
}

// A converged solve, then a failed one into the same directory: the failed run's set is
// its report alone (the earlier result.vtu is gone), and a file of the user's stays.
TEST(FailedSolve, AfterAConvergedRunNoOldResultRemains) {
  const ScratchDir scratch("failed_after_good");
  const fs::path& dir = scratch.path;
  const fs::path out = dir / "out";
  nlohmann::json j = cubeScene(dir);
  ASSERT_TRUE(runSolveJob(parseScene(j.dump(), dir / "scene.json"), out, false).solve.converged());
  EXPECT_EQ(filesIn(out), (std::set<std::string>{"result.vtu", "solve.json"}));
  std::ofstream(out / "notes.txt") << "mine";
  j["solver"]["max_iterations"] = 20;
  EXPECT_FALSE(runSolveJob(parseScene(j.dump(), dir / "scene.json"), out, false).solve.converged());
  EXPECT_EQ(filesIn(out), (std::set<std::string>{"notes.txt", "solve.json"}));
  EXPECT_EQ(readJson(out / "solve.json")["converged"], false);
}

// Scene outputs are plain file names inside --out, each taken once; anything else is refused
// naming the key.
TEST(SceneOutputs, PathsOutsideTheOutputDirectoryAndCollisionsAreRefused) {
  const ScratchDir scratch("scene_outputs");
  const fs::path& dir = scratch.path;
  for (const auto& [key, value, expect] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"result", "/tmp/elsewhere.vtu", "outputs.result"},
           {"result", "../up.vtu", "outputs.result"},
           {"report", "sub/solve.json", "outputs.report"},
           {"report", "result.vtu", "is also outputs.result"},
           {"history", "solve.json", "is also outputs.report"},
           {"report", "history.schema.tsv", "'history.schema.tsv' is also outputs.report"}}) {
    nlohmann::json j = cubeScene(dir);
    j["outputs"] = {{"result", "result.vtu"}, {"report", "solve.json"}, {"history", "history.tsv"}};
    j["outputs"][key] = value;
    expectInputError([&] { parseScene(j.dump(), dir / "scene.json"); }, {expect});
  }
}

// Explicit dynamics through the solve job driven far beyond what the tissue can follow (the
// top face of a 10 mm cube moved 12 mm down in 1 ms): the solve fails with a status,
// nothing but the report (no result.vtu) is left, and nothing written holds NaN.
TEST(FailedSolve, ExplicitBlowUpLeavesNoResult) {
  const ScratchDir scratch("failed_explicit");
  const fs::path& dir = scratch.path;
  nlohmann::json j = cubeScene(dir);
  j["boundary_conditions"][1]["displacement_mm"] = {0, 0, -12};
  j["solver"] = nlohmann::json::parse(
      R"({"type": "explicit", "duration_s": 0.05, "ramp_shape": "linear", "ramp_s": 0.001, "threads": 1})");
  const fs::path out = dir / "out";
  const SolveJobReport r = runSolveJob(parseScene(j.dump(), dir / "scene.json"), out, false);
  std::printf("explicit, 12 mm in 1 ms: %s\n", r.solve.message.c_str());
  EXPECT_NE(r.solve.status, SolveStatus::Converged);
  EXPECT_FALSE(fs::exists(out / "result.vtu"));
  EXPECT_EQ(filesIn(out), std::set<std::string>{"solve.json"});
  const nlohmann::json rep = readJson(out / "solve.json");
  EXPECT_EQ(rep["converged"], false);
  EXPECT_TRUE(std::isfinite(rep["max_displacement_mm"].get<double>()));
}

// A node both fixed and prescribed through the scene: an InputError naming both conditions
// and the node, from resolveScene, runSolveJob (no output directory created) and the CLI
// (exit 3). A node prescribed by two conditions likewise.
TEST(ConflictingConstraints, SceneNamesTheConditionsAndTheNode) {
  const ScratchDir scratch("conflict");
  const fs::path& dir = scratch.path;
  nlohmann::json j = cubeScene(dir);
  j["boundary_conditions"][1]["nodes"] = nlohmann::json::parse(R"({"box": {"min": [-1, -1, -1], "max": [11, 11, 1]}})");
  const Scene scene = parseScene(j.dump(), dir / "scene.json");
  const TetMesh mesh = readMeshVtu(dir / "cube.vtu");
  expectInputError([&] { resolveScene(scene, mesh); },
                   {"scene.json: boundary_conditions[1]: node ", " is also fixed by ", "boundary_conditions[0]"});
  const fs::path out = dir / "out";
  expectInputError([&] { runSolveJob(scene, out, false); }, {"boundary_conditions[1]", "also fixed"});
  EXPECT_FALSE(fs::exists(out));
  const CliRun cli = runCli("solve --quiet --scene " + writeScene(j, dir).string() + " --out " + out.string());
  EXPECT_EQ(cli.code, 3) << cli.out;
  EXPECT_NE(cli.out.find("boundary_conditions[1]: node"), std::string::npos) << cli.out;
  EXPECT_FALSE(fs::exists(out));

  j = cubeScene(dir);
  j["boundary_conditions"].push_back(j["boundary_conditions"][1]);
  j["boundary_conditions"][2]["displacement_mm"] = {0, 0, -2};
  expectInputError([&] { resolveScene(parseScene(j.dump(), dir / "scene.json"), mesh); },
                   {"scene.json: boundary_conditions[2]: node ", " is already prescribed by ", "boundary_conditions[1]"});
}

// A body with no kinematic constraint (only loads, or only contact) is refused when the
// scene is read, naming the file and `boundary_conditions`; the CLI exits 3, writes nothing.
TEST(FreeFloatingBody, SceneIsRefusedNamingTheKey) {
  const ScratchDir scratch("floating");
  const fs::path& dir = scratch.path;
  nlohmann::json j = cubeScene(dir);
  j["boundary_conditions"] = nlohmann::json::parse(R"([
    {"type": "force", "force_N": [0, 0, -0.001], "nodes": {"plane": {"point": [0, 0, 9.999], "normal": [0, 0, 1]}}},
    {"type": "gravity", "acceleration_mm_s2": [0, 0, -9810]}
  ])");
  expectInputError([&] { parseScene(j.dump(), dir / "scene.json"); }, {"scene.json", "boundary_conditions", "float free"});
  j["boundary_conditions"] = nlohmann::json::parse(R"([{"type": "contact", "nodes": "all", "surface": "mesh_exterior"}])");
  expectInputError([&] { parseScene(j.dump(), dir / "scene.json"); }, {"boundary_conditions", "float free"});
  const fs::path out = dir / "out";
  const CliRun cli = runCli("solve --quiet --scene " + writeScene(j, dir).string() + " --out " + out.string());
  EXPECT_EQ(cli.code, 3) << cli.out;
  EXPECT_NE(cli.out.find("float free"), std::string::npos) << cli.out;
  EXPECT_FALSE(fs::exists(out));
}

// NaN or Inf in an image given to the registration (preop T1 as NRRD or NIfTI, intraop image
// as gzipped NIfTI — whose reader would silently turn them into 0) or to the mesher (as a
// labelmap): InputError naming the file; the output directory gets nothing.
TEST(NonFiniteImage, RegistrationAndMesherNameTheFileAndWriteNothing) {
  const ScratchDir scratch("nonfinite");
  const fs::path& dir = scratch.path;
  fs::create_directories(dir);
  const LabelImage labels = slabLabels();
  writeLabelImage(labels, dir / "labels.nrrd");
  ScalarImage good = imageLike(labels), nan = good, inf = good;
  nan.data[labels.geometry.linear(10, 10, 10)] = std::numeric_limits<float>::quiet_NaN();
  inf.data[labels.geometry.linear(3, 4, 5)] = -std::numeric_limits<float>::infinity();
  writeScalarImage(good, dir / "t1.nrrd");
  writeScalarImage(nan, dir / "t1_nan.nrrd");
  writeScalarImage(nan, dir / "t1_nan.nii");
  writeScalarImage(inf, dir / "intraop_inf.nii.gz");
  {
    std::ofstream f(dir / "nodes.txt");
    for (int i = 0; i < 5; ++i) f << i << " 0 0 0\n";
  }
  RegistrationOptions o;
  o.meshSizeMm = 8;
  o.figures = false;
  auto inputs = [&](const char* t1) {
    RegistrationInputs in;
    in.preopImage = dir / t1;
    in.preopLabels = dir / "labels.nrrd";
    in.evidence.nodeDisplacements = dir / "nodes.txt";
    return in;
  };
  const fs::path out = dir / "out";
  for (const char* t1 : {"t1_nan.nrrd", "t1_nan.nii"}) {
    expectInputError([&] { runRegistration(inputs(t1), o, out); }, {t1, "NaN or Inf"});
    EXPECT_TRUE(filesIn(out).empty()) << t1;
  }
  RegistrationInputs in = inputs("t1.nrrd");
  in.intraopImage = dir / "intraop_inf.nii.gz";
  expectInputError([&] { runRegistration(in, o, out); }, {"intraop_inf.nii.gz", "NaN or Inf"});
  EXPECT_TRUE(filesIn(out).empty());
  // the mesher reads labelmaps as integers: a float image (here with NaN) is refused by name
  expectInputError([&] { meshLabelImage(readLabelImage(dir / "t1_nan.nrrd"), {}); }, {"t1_nan.nrrd", "pixel type"});
  const CliRun cli = runCli("mesh --labels " + (dir / "t1_nan.nrrd").string() + " --out " + (dir / "m.vtu").string());
  EXPECT_EQ(cli.code, 3) << cli.out;
  EXPECT_NE(cli.out.find("t1_nan.nrrd"), std::string::npos) << cli.out;
  EXPECT_FALSE(fs::exists(dir / "m.vtu"));
}
