// The explicit-dynamics example of docs/scene.md runs through the solve job: it reaches its
// end time, writes result.vtu and history.tsv (+ schema), and its final reaction lies
// between the fully relaxed and the instantaneous static responses of the same sample.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "fem/box_mesh.h"
#include "fem/newton_solver.h"
#include "mesh/mesh_io.h"
#include "pipeline/scene.h"
#include "pipeline/solve_job.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {
// The n-th ```json block of docs/scene.md.
std::string docJsonBlock(int n) {
  std::ifstream in(std::string(BRAINSHIFT_SOURCE_DIR) + "/docs/scene.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  std::size_t start = std::string::npos, from = 0;
  for (int i = 0; i <= n; ++i) {
    start = doc.find("```json\n", from);
    if (start == std::string::npos) return {};
    from = start + 8;
  }
  return doc.substr(start + 8, doc.find("```", start + 8) - start - 8);
}

// Σ f_int,z over the top nodes at the static solution of `m` with the same constraints, N.
double staticTopReaction(const TetMesh& mesh, const Material& m, const BoundaryConditions& bc, double top) {
  const FeModel model(mesh, {{1, m, 1e-3}});
  Eigen::Matrix3Xd u, f;
  EXPECT_TRUE(solveNewton(model, bc, u).converged());
  ForceWorkspace ws = model.makeWorkspace();
  model.internalForce(u, f, ws);
  double r = 0;
  for (int i = 0; i < mesh.nodeCount(); ++i)
    if (mesh.X(2, i) > top - 1e-9) r += f(2, i);
  return r * 1e-6;
}
}  // namespace

TEST(ExplicitScene, DocumentedExampleRunsAndItsReactionIsBetweenRelaxedAndInstantaneous) {
  const fs::path dir = fs::temp_directory_path() / "brainshift_explicit_scene_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  BoxMeshOptions bo;
  bo.nx = bo.ny = bo.nz = 2;
  bo.size = Eigen::Vector3d::Constant(13.0);
  const TetMesh mesh = boxMesh(bo);
  writeMeshVtu(mesh, dir / "cube13.vtu");
  const std::string text = docJsonBlock(1);
  ASSERT_FALSE(text.empty()) << "docs/scene.md has no second json example";
  const Scene scene = parseScene(text, dir / "scene.json");
  ASSERT_EQ(scene.solver.type, SolverKind::Explicit);
  const SolveJobReport rep = runSolveJob(scene, dir / "out", false);
  ASSERT_EQ(rep.solve.status, SolveStatus::Converged) << rep.solve.message;
  EXPECT_TRUE(fs::exists(dir / "out" / "result.vtu"));
  ASSERT_TRUE(fs::exists(dir / "out" / "history.tsv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "history.schema.tsv"));
  // last row of the history: t = duration, reaction_z
  std::ifstream h(dir / "out" / "history.tsv");
  std::string header, line, last;
  std::getline(h, header);
  EXPECT_EQ(header.rfind("time_s\ttime_step_s\treaction_x_N\treaction_y_N\treaction_z_N\tkinetic_energy_J", 0), 0u) << header;
  int rows = 0;
  while (std::getline(h, line))
    if (!line.empty()) last = line, ++rows;
  EXPECT_GE(rows, 150);  // 0.312 s every 2 ms
  std::istringstream ls(last);
  double t, dt, rx, ry, rz, ke;
  ls >> t >> dt >> rx >> ry >> rz >> ke;
  EXPECT_NEAR(t, scene.solver.durationS, 1e-9);
  // static brackets with the same constraints: bottom fixed, top moved 2.6 mm down
  BoundaryConditions bc;
  for (int i = 0; i < mesh.nodeCount(); ++i) {
    if (mesh.X(2, i) < 1e-9) bc.fixedNodes.push_back(i);
    if (mesh.X(2, i) > 13 - 1e-9) bc.prescribed.push_back({i, Eigen::Vector3d(0, 0, -2.6), {true, true, true}});
  }
  const OgdenViscoelastic mat = OgdenViscoelastic::seedBrain(0.49);
  const double relaxed = staticTopReaction(mesh, mat.longTerm(), bc, 13);
  const double instant = staticTopReaction(mesh, mat.elastic, bc, 13);
  std::printf("500 mm/min to 20 %%: reaction %.4g N; static relaxed %.4g N, instantaneous %.4g N (%d steps)\n", rz,
              relaxed, instant, rep.solve.iterations);
  EXPECT_LT(rz, relaxed);  // compressive (negative), stiffer than relaxed...
  EXPECT_GT(rz, instant);  // ...softer than instantaneous
}

TEST(ExplicitScene, BadExplicitKeysAreNamed) {
  const fs::path dir = fs::temp_directory_path() / "brainshift_explicit_scene_keys";
  fs::create_directories(dir);
  std::ofstream(dir / "cube13.vtu") << "placeholder";
  const std::string text = docJsonBlock(1);
  ASSERT_FALSE(text.empty());
  auto expectError = [&](const std::string& from, const std::string& to, const std::string& key) {
    std::string t = text;
    const auto at = t.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    try {
      parseScene(t, dir / "scene.json");
      ADD_FAILURE() << "accepted " << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expectError("\"ramp_shape\": \"linear\"", "\"ramp_shape\": \"cubic\"", "ramp_shape");
  expectError("\"ramp_shape\": \"linear\"", "\"ramp_shape\": \"smooth\"", "ramp_rate_mm_s");  // a rate needs a linear ramp
  expectError("\"damping_per_s\": 20", "\"damping_per_s\": 20, \"mass_scale\": 0", "mass_scale");
  expectError("\"damping_per_s\": 20", "\"damping_per_s\": 20, \"ramp_s\": 0.1", "ramp_rate_mm_s");
  expectError("\"duration_s\": 0.312", "\"duration_s\": 0", "duration_s");
}
