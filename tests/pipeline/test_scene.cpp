#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "pipeline/scene.h"
#include "pipeline/solve_job.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::temp_directory_path() / "brainshift_scene_test";

// A valid scene; tests patch one piece at a time.
nlohmann::json goodScene() {
  fs::create_directories(kDir);
  std::ofstream(kDir / "mesh.vtu") << "placeholder";
  std::ofstream(kDir / "nodes.txt") << "0 0 0 1\n";
  return nlohmann::json::parse(R"({
    "description": "test",
    "mesh": {"file": "mesh.vtu"},
    "materials": [
      {"labels": [1], "model": "bimodular"},
      {"labels": [2], "model": "neo-hookean", "E_Pa": 10, "nu": 0.1, "density_kg_m3": 1000},
      {"labels": [3], "model": "ogden", "E_Pa": 3600, "alpha": -4.7, "nu": 0.49},
      {"labels": [4], "model": "ogden-viscoelastic"}
    ],
    "boundary_conditions": [
      {"type": "fixed", "nodes": {"label": 4}},
      {"type": "displacement", "nodes": {"all_of": [{"surface": [1, 0]}, {"sphere": {"centre": [0, 0, 0], "radius_mm": 30}}]},
       "displacement_mm": [0, 0, -8]},
      {"type": "gravity", "acceleration_mm_s2": [0, 0, -9810]}
    ],
    "solver": {"type": "dynamic-relaxation", "tolerance_mm": 0.01}
  })");
}

Scene parse(const nlohmann::json& j) { return parseScene(j.dump(), kDir / "scene.json"); }

void expectError(const nlohmann::json& j, const std::string& fragment) {
  try {
    parse(j);
    ADD_FAILURE() << "accepted a scene that should fail with '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scene.json"), std::string::npos) << e.what();
  }
}

// Two unit cubes side by side along x, 6 tets each: labels 1 (x<1) and 4 (x>1).
TetMesh twoCubes() {
  TetMesh m;
  m.X.resize(3, 12);
  for (int i = 0; i < 12; ++i) m.X.col(i) << (i % 3), (i / 3) % 2, i / 6;
  auto id = [](int x, int y, int z) { return x + 3 * y + 6 * z; };
  const int paths[6][2] = {{1, 3}, {1, 5}, {2, 3}, {2, 6}, {4, 5}, {4, 6}};
  m.tets.resize(4, 12);
  m.labels.resize(12);
  for (int c = 0; c < 2; ++c)
    for (int t = 0; t < 6; ++t) {
      auto v = [&](int b) { return id(c + (b & 1), (b >> 1) & 1, (b >> 2) & 1); };
      m.tets.col(6 * c + t) << v(0), v(paths[t][0]), v(paths[t][1]), v(7);
      if (tetVolume(m, 6 * c + t) < 0) std::swap(m.tets(2, 6 * c + t), m.tets(3, 6 * c + t));
      m.labels[6 * c + t] = c == 0 ? 1 : 4;
    }
  computeBoundaryFacets(m);
  return m;
}

}  // namespace

TEST(Scene, ValidSceneParses) {
  const Scene s = parse(goodScene());
  EXPECT_EQ(s.materials.size(), 4u);
  EXPECT_TRUE(std::holds_alternative<Bimodular>(s.materials[0].material));
  EXPECT_TRUE(std::holds_alternative<OgdenViscoelastic>(s.materials[3].material));
  ASSERT_EQ(s.boundaryConditions.size(), 3u);
  EXPECT_EQ(s.boundaryConditions[1].nodes.kind, NodeSelector::Kind::AllOf);
  EXPECT_EQ(s.mesh.file, kDir / "mesh.vtu");
  EXPECT_DOUBLE_EQ(s.solver.toleranceMm, 0.01);
}

TEST(Scene, BadInputNamesTheKey) {
  auto j = goodScene();
  j["mesh"]["colour"] = "red";
  expectError(j, "mesh.colour: unknown key");
  j = goodScene();
  j["materials"][1]["nu"] = 0.5;
  expectError(j, "materials[1]");
  j = goodScene();
  j["materials"][1]["E_Pa"] = -3;
  expectError(j, "materials[1]");
  j = goodScene();
  j["materials"][2]["alpha"] = 0;
  expectError(j, "materials[2]");
  j = goodScene();
  j["materials"][1]["E_Pa"] = "stiff";
  expectError(j, "materials[1].E_Pa: expected a number");
  j = goodScene();
  j["materials"][1]["labels"] = {1};
  expectError(j, "already has a material");
  j = goodScene();
  j["mesh"]["file"] = "missing.vtu";
  expectError(j, "mesh.file: file not found");
  j = goodScene();
  j["boundary_conditions"] = nlohmann::json::array({j["boundary_conditions"][2]});
  expectError(j, "float free");
  j = goodScene();
  j["boundary_conditions"][0]["type"] = "glue";
  expectError(j, "boundary_conditions[0].type: unknown boundary condition");
  j = goodScene();
  j["boundary_conditions"][1]["nodes"] = {{"sphere", {{"centre", {0, 0, 0}}, {"radius_mm", -1}}}};
  expectError(j, "radius_mm: must be > 0");
  j = goodScene();
  j["solver"]["type"] = "magic";
  expectError(j, "solver.type");
  j = goodScene();
  j["solver"] = {{"type", "newton"}, {"max_factor_gb", -1}};
  expectError(j, "solver.max_factor_gb: must be ≥ 0");
  j = goodScene();
  j["solver"] = {{"type", "newton"}, {"factor_threads", -2}};
  expectError(j, "solver.factor_threads: must be ≥ 0");
  j = goodScene();
  j["solver"] = {{"type", "newton"}, {"linear_solver", "gmres"}};
  expectError(j, "solver.linear_solver: unknown linear solver 'gmres'");
  for (const char* name : {"auto", "direct", "iterative"}) {
    j = goodScene();
    j["solver"] = {{"type", "newton"}, {"linear_solver", name}};
    NewtonLinearSolver named = NewtonLinearSolver::Auto;
    ASSERT_TRUE(parseNewtonLinearSolver(name, named));
    EXPECT_EQ(parse(j).solver.linearSolver, named);
  }
  // keys of another solver type are named, not ignored
  j = goodScene();
  j["solver"]["factor_threads"] = 1;
  expectError(j, "solver.factor_threads: applies to solver type 'newton' only, not 'dynamic-relaxation'");
  j = goodScene();
  j["solver"]["type"] = "newton";  // goodScene's tolerance_mm is dynamic relaxation's
  expectError(j, "solver.tolerance_mm: applies to solver type 'dynamic-relaxation' only, not 'newton'");
  j = goodScene();
  j["solver"]["mass_scale"] = 10;
  expectError(j, "solver.mass_scale: applies to solver type 'explicit' only");
  j = goodScene();  // named for its solver type before its value is checked
  j["solver"]["ramp_rate_mm_s"] = 5;
  expectError(j, "solver.ramp_rate_mm_s: applies to solver type 'explicit' only");
  j = goodScene();
  j["materials"][0]["model"] = "jelly";
  expectError(j, "materials[0].model");
  // contact surface model: smoothed with its spacing, or faceted (no spacing)
  j = goodScene();
  j["boundary_conditions"].push_back({{"type", "contact"}, {"nodes", "all"}, {"surface", "mesh_exterior"},
                                      {"surface_model", "smoothed"}, {"spacing_mm", 0.5}});
  {
    const Scene sc = parse(j);
    EXPECT_TRUE(sc.boundaryConditions.back().smoothed);
    EXPECT_EQ(sc.boundaryConditions.back().spacingMm, 0.5);
  }
  j["boundary_conditions"][3]["surface_model"] = "nurbs";
  expectError(j, "boundary_conditions[3].surface_model: 'faceted' or 'smoothed', not 'nurbs'");
  j["boundary_conditions"][3]["surface_model"] = "smoothed";
  j["boundary_conditions"][3]["spacing_mm"] = 0;
  expectError(j, "boundary_conditions[3].spacing_mm: must be > 0");
  j["boundary_conditions"][3]["surface_model"] = "faceted";
  j["boundary_conditions"][3]["spacing_mm"] = 1;
  expectError(j, "boundary_conditions[3].spacing_mm: only with \"surface_model\": \"smoothed\"");
  EXPECT_THROW(parseScene("{ not json", kDir / "scene.json"), InputError);
  EXPECT_THROW(readScene(kDir / "absent.json"), InputError);
}

TEST(Scene, ResolveSelectsNodesAndCatchesConflicts) {
  const TetMesh mesh = twoCubes();
  auto j = goodScene();
  j["materials"] = nlohmann::json::parse(R"([{"labels": [1, 4], "model": "neo-hookean", "E_Pa": 3000, "nu": 0.49}])");
  j["boundary_conditions"] = nlohmann::json::parse(R"([
    {"type": "fixed", "nodes": {"plane": {"point": [1.9, 0, 0], "normal": [1, 0, 0]}}},
    {"type": "displacement", "nodes": {"box": {"min": [-0.1, -0.1, -0.1], "max": [0.1, 1.1, 1.1]}}, "displacement_mm": [-1, 0, 0]},
    {"type": "pressure", "surface": [1, 0], "pressure_Pa": 100}
  ])");
  const Scene scene = parse(j);
  const SceneLoads L = resolveScene(scene, mesh);
  EXPECT_EQ(L.fixed.size(), 4u);           // x = 2 face
  EXPECT_EQ(L.prescribedIds.size(), 4u);   // x = 0 face
  EXPECT_DOUBLE_EQ(L.prescribedU(0, 0), -1.0);
  // Pressure on the closed exterior of label 1 (5 faces, not the 1|4 interface): net force
  // = −p ∮ n dA over those faces = −p (−(face x=1 normal)) · 1 = +p ... along +x.
  const FeModel model(mesh, sceneRegions(scene));
  Eigen::Vector3d net = Eigen::Vector3d::Zero();
  for (const auto& f : sceneBoundaryConditions(L, model, mesh).forces) net += f.f;
  EXPECT_NEAR(net.x(), 100.0, 1e-9);
  EXPECT_NEAR(net.y(), 0.0, 1e-9);
  EXPECT_NEAR(net.z(), 0.0, 1e-9);

  // A node both fixed and prescribed.
  j["boundary_conditions"][1]["nodes"] = "all";
  try {
    resolveScene(parse(j), mesh);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("also fixed"), std::string::npos) << e.what();
  }
  // Two contact conditions must name the same surface, surface_model and spacing: one rigid
  // surface per scene.
  j["boundary_conditions"][1]["nodes"] = {{"box", {{"min", {-0.1, -0.1, -0.1}}, {"max", {0.1, 1.1, 1.1}}}}};
  j["boundary_conditions"].push_back({{"type", "contact"}, {"nodes", {{"label", 1}}}, {"surface", "mesh_exterior"}});
  j["boundary_conditions"].push_back({{"type", "contact"}, {"nodes", {{"label", 4}}}, {"surface", "mesh_exterior"}});
  EXPECT_TRUE(resolveScene(parse(j), mesh).hasContact);  // the same surface twice is one surface
  j["boundary_conditions"][4]["surface_model"] = "smoothed";
  try {
    resolveScene(parse(j), mesh);
    FAIL() << "a faceted and a smoothed contact surface accepted in one scene";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("boundary_conditions[4]: only one rigid contact surface per scene"),
              std::string::npos) << e.what();
  }
  // A mesh label without material, and a material label absent from the mesh.
  auto k = goodScene();
  k["materials"] = nlohmann::json::parse(R"([{"labels": [1], "model": "bimodular"}])");
  k["boundary_conditions"] = nlohmann::json::parse(R"([{"type": "fixed", "nodes": "all"}])");
  EXPECT_THROW(resolveScene(parse(k), mesh), InputError);
  k["materials"] = nlohmann::json::parse(R"([{"labels": [1, 4, 9], "model": "bimodular"}])");
  EXPECT_THROW(resolveScene(parse(k), mesh), InputError);
  // An empty selection names the selector.
  k["materials"] = nlohmann::json::parse(R"([{"labels": [1, 4], "model": "bimodular"}])");
  k["boundary_conditions"] = nlohmann::json::parse(R"([{"type": "fixed", "nodes": {"sphere": {"centre": [50, 50, 50], "radius_mm": 1}}}])");
  try {
    resolveScene(parse(k), mesh);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("boundary_conditions[0].nodes: selects no node"), std::string::npos) << e.what();
  }
}

// The complete example in docs/scene.md must stay a valid scene.
TEST(Scene, DocumentedExampleParses) {
  std::ifstream in(std::string(BRAINSHIFT_SOURCE_DIR) + "/docs/scene.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const auto start = doc.find("```json\n"), end = doc.find("```", start + 8);
  ASSERT_NE(start, std::string::npos);
  const fs::path dir = kDir / "doc_example";
  fs::create_directories(dir / "case");
  std::ofstream(dir / "case" / "preop_labels.nrrd") << "placeholder";
  const Scene s = parseScene(doc.substr(start + 8, end - start - 8), dir / "scene.json");
  EXPECT_EQ(s.materials.size(), 3u);
  EXPECT_EQ(s.boundaryConditions.size(), 3u);
  EXPECT_EQ(s.mesh.meshing.labelSizeMm.at(2), 3.0);
}

// Values that would crash or wrap (a huge thread count, integers beyond int, a repeated key,
// 1e400) are InputErrors naming the key.
TEST(Scene, HugeThreadsWrappedIntegersAndRepeatedKeysNameTheKey) {
  auto j = goodScene();
  j["solver"]["threads"] = 100000;
  expectError(j, "scene.json: solver.threads: thread count 100000 is outside 0..256");
  j = goodScene();
  j["solver"] = {{"type", "newton"}, {"factor_threads", 1000}};
  expectError(j, "solver.factor_threads: thread count 1000 is outside 0..256");
  j = goodScene();
  j["solver"]["max_iterations"] = 4294967297;  // 1 once cast to int
  expectError(j, "solver.max_iterations: integer 4294967297 is out of range");
  j = goodScene();
  j["materials"][0]["labels"] = {4294967297};
  expectError(j, "materials[0].labels: integer 4294967297 is out of range");
  std::string text = goodScene().dump();
  text.insert(text.rfind('}'), R"(, "solver": {"type": "newton"})");
  try {
    parseScene(text, kDir / "scene.json");
    ADD_FAILURE() << "a repeated key was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: solver: key given twice"), std::string::npos) << e.what();
  }
  text = goodScene().dump();
  text.replace(text.find("0.01"), 4, "1e400");
  try {
    parseScene(text, kDir / "scene.json");
    ADD_FAILURE() << "1e400 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scene.json: solver.tolerance_mm: "), std::string::npos) << e.what();
  }
}
