#pragma once
// Shared helpers of the stability suite: labelled box meshes, solver cross-checks, output
// directory checks.
#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <set>
#include <string>
#include <unistd.h>

#include "fem/box_mesh.h"
#include "fem/dynamic_relaxation.h"
#include "fem/newton_solver.h"

namespace brainshift::stability {

/// Box mesh whose tet labels come from `labelAt(centroid)`; boundary facets recomputed.
inline TetMesh labelledBox(const BoxMeshOptions& o, const std::function<int(const Eigen::Vector3d&)>& labelAt) {
  TetMesh m = boxMesh(o);
  for (int t = 0; t < m.tetCount(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) c += 0.25 * m.X.col(m.tets(a, t));
    m.labels[t] = labelAt(c);
  }
  computeBoundaryFacets(m);
  return m;
}

/// max_i |a_i − b_i| over nodes, mm.
inline double maxNodalDifference(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  return (a - b).colwise().norm().maxCoeff();
}

/// A fresh per-process temporary directory (tests run as parallel processes), removed with
/// everything in it when the test ends.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("brainshift_stability_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

/// The bytes of a file ("" when it cannot be read).
inline std::string fileBytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// File names in `dir` (empty when it does not exist).
inline std::set<std::string> filesIn(const std::filesystem::path& dir) {
  std::set<std::string> s;
  if (!std::filesystem::exists(dir)) return s;
  for (const auto& e : std::filesystem::directory_iterator(dir)) s.insert(e.path().filename().string());
  return s;
}

}  // namespace brainshift::stability
