#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/node_selection.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {
// 3×3×3 grid of nodes (spacing 1) and 6 tets per cell; the cell with x < 1 is label 2.
TetMesh grid() {
  TetMesh m;
  m.X.resize(3, 27);
  auto id = [](int i, int j, int k) { return i + 3 * j + 9 * k; };
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) m.X.col(id(i, j, k)) << i, j, k;
  const int paths[6][2] = {{1, 3}, {1, 5}, {2, 3}, {2, 6}, {4, 5}, {4, 6}};
  std::vector<Eigen::Vector4i> tets;
  std::vector<int> labels;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        auto v = [&](int b) { return id(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1)); };
        for (const auto& p : paths) {
          tets.emplace_back(v(0), v(p[0]), v(p[1]), v(7));
          labels.push_back(i == 0 ? 2 : 1);
        }
      }
  m.tets.resize(4, static_cast<Eigen::Index>(tets.size()));
  m.labels.resize(static_cast<Eigen::Index>(tets.size()));
  for (std::size_t t = 0; t < tets.size(); ++t) {
    m.tets.col(static_cast<Eigen::Index>(t)) = tets[t];
    m.labels[static_cast<Eigen::Index>(t)] = labels[t];
    if (tetVolume(m, static_cast<int>(t)) < 0) std::swap(m.tets(2, t), m.tets(3, t));
  }
  computeBoundaryFacets(m);
  return m;
}
}  // namespace

TEST(NodeSelection, GeometricSelectorsAndSetAlgebra) {
  const TetMesh m = grid();
  EXPECT_EQ(nodesInBox(m, {-0.1, -0.1, -0.1}, {0.1, 2.1, 2.1}).size(), 9u);  // face x = 0
  EXPECT_EQ(nodesInSphere(m, {1, 1, 1}, 1.01).size(), 7u);                  // centre + 6 neighbours
  EXPECT_EQ(nodesOnPlaneSide(m, {0, 0, 1.5}, {0, 0, 1}).size(), 9u);         // top layer
  EXPECT_EQ(nodesOfLabel(m, 2).size(), 18u);                                 // x ∈ {0, 1}
  const NodeSet a{1, 3, 5, 7}, b{3, 4, 5};
  EXPECT_EQ(intersectNodes(a, b), (NodeSet{3, 5}));
  EXPECT_EQ(uniteNodes(a, b), (NodeSet{1, 3, 4, 5, 7}));
  EXPECT_EQ(subtractNodes(a, b), (NodeSet{1, 7}));
}

TEST(NodeSelection, InterfaceAndExteriorSurfaces) {
  const TetMesh m = grid();
  EXPECT_EQ(nodesOnInterface(m, 1, 2).size(), 9u);  // plane x = 1
  EXPECT_EQ(nodesOnInterface(m, 2, 1), nodesOnInterface(m, 1, 2));
  // Exterior: all 26 boundary nodes of the 3×3×3 grid, split by label side.
  EXPECT_EQ(uniteNodes(nodesOnInterface(m, 1, 0), nodesOnInterface(m, 2, 0)).size(), 26u);
  EXPECT_EQ(exteriorNodes(m), uniteNodes(nodesOnInterface(m, 1, 0), nodesOnInterface(m, 2, 0)));
  EXPECT_TRUE(nodesOnInterface(m, 1, 7).empty());
}

TEST(NodeSelection, DisplacementFileParsingAndErrors) {
  const fs::path p = fs::temp_directory_path() / "brainshift_nodes.csv";
  std::ofstream(p) << "id,ux,uy,uz\n# craniotomy\n3, 0.5, -1, 2\n\n7 1e-3 0 -8  # sinks\n";
  const NodeDisplacements d = readNodeDisplacements(p, 27);
  EXPECT_EQ(d.ids, (std::vector<int>{3, 7}));
  EXPECT_DOUBLE_EQ(d.u(1, 0), -1.0);
  EXPECT_DOUBLE_EQ(d.u(2, 1), -8.0);
  auto expectError = [&](const std::string& text, const std::string& fragment) {
    std::ofstream(p) << text;
    try {
      readNodeDisplacements(p, 27);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
  };
  expectError("1 0 0 0\n1 0 0 1\n", "given twice");
  expectError("1 0 0 0\n30 0 0 1\n", "outside the mesh");
  expectError("1 0 0\n", ":1:");
  expectError("1 0 0 nan\n", ":1:");  // not a number: refused at parse
  expectError("1 0 0 0\nx 0 0 0\n", ":2:");
  expectError("", "no entries");
  EXPECT_THROW(readNodeDisplacements("/nonexistent/n.csv", 27), InputError);
}
