#pragma once
// The stability suite's small solve scene: a 10 mm cube, bottom fixed, top pressed.
#include <filesystem>
#include <fstream>
#include <string>
#include <nlohmann/json.hpp>

#include "fem/box_mesh.h"
#include "mesh/mesh_io.h"

namespace brainshift::stability {

/// A 10 mm cube (4³ cells) written as `dir`/cube.vtu, and a DR scene on it: bottom fixed,
/// top pressed 1 mm; tests patch one piece.
inline nlohmann::json cubeScene(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  writeMeshVtu(boxMesh({}), dir / "cube.vtu");
  return nlohmann::json::parse(R"({
    "mesh": {"file": "cube.vtu"},
    "materials": [{"labels": [1], "model": "neo-hookean", "E_Pa": 3000, "nu": 0.49}],
    "boundary_conditions": [
      {"type": "fixed", "nodes": {"plane": {"point": [0, 0, 0.001], "normal": [0, 0, -1]}}},
      {"type": "displacement", "displacement_mm": [0, 0, -1], "nodes": {"plane": {"point": [0, 0, 9.999], "normal": [0, 0, 1]}}}
    ],
    "solver": {"type": "dynamic-relaxation", "tolerance_mm": 0.01, "threads": 1}
  })");
}

/// Writes scene text as `dir`/scene.json (text that JSON values cannot hold, e.g. a key
/// given twice); its path.
inline std::filesystem::path writeSceneText(const std::string& text, const std::filesystem::path& dir) {
  std::ofstream(dir / "scene.json") << text;
  return dir / "scene.json";
}

/// Writes the scene as `dir`/scene.json; its path.
inline std::filesystem::path writeScene(const nlohmann::json& j, const std::filesystem::path& dir) {
  return writeSceneText(j.dump(2), dir);
}

}  // namespace brainshift::stability
