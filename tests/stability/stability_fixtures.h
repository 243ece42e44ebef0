#pragma once
// Small inputs the stability suite builds its bad cases from: a cube solve scene and a
// slab labelmap.
#include <filesystem>
#include <fstream>
#include <string>
#include <nlohmann/json.hpp>

#include "core/image_grid.h"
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

/// A small labelmap (2 mm voxels, 40 mm cube) with the registration's labels 1–4 as slabs:
/// brainstem (4) at the bottom, ventricles (2) and tumour (3) at the sides, parenchyma (1).
inline LabelImage slabLabels() {
  LabelImage l;
  l.geometry.size = {20, 20, 20};
  l.geometry.spacing = Eigen::Vector3d::Constant(2.0);
  l.data.assign(l.geometry.voxelCount(), 0);
  for (int k = 2; k < 18; ++k)
    for (int j = 2; j < 18; ++j)
      for (int i = 2; i < 18; ++i) l.data[l.geometry.linear(i, j, k)] = k < 5 ? 4 : (i < 6 ? 2 : (i > 13 ? 3 : 1));
  return l;
}

}  // namespace brainshift::stability
