#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "mesh/mesh_io.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {
TetMesh twoTets() {
  TetMesh m;
  m.X.resize(3, 5);
  m.X << 0, 1, 0, 0, 1,
         0, 0, 1, 0, 1,
         0, 0, 0, 1, 1;
  m.X.array() += 10.0;
  m.tets.resize(4, 2);
  m.tets.col(0) << 0, 1, 2, 3;
  m.tets.col(1) << 1, 2, 3, 4;
  for (int t = 0; t < 2; ++t)
    if (tetVolume(m, t) < 0) std::swap(m.tets(2, t), m.tets(3, t));
  m.labels.resize(2);
  m.labels << 1, 3;
  computeBoundaryFacets(m);
  return m;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST(MeshIo, VtuRoundTripKeepsNodesTetsLabelsAndSaysLps) {
  const TetMesh m = twoTets();
  const fs::path p = fs::temp_directory_path() / "brainshift_test_mesh.vtu";
  MeshFields f;
  f.point.push_back({"displacement", Eigen::MatrixXd::Random(3, 5)});
  f.cell.push_back({"quality", Eigen::MatrixXd::Ones(1, 2)});
  writeMeshVtu(m, p, f);
  const std::string xml = slurp(p);
  EXPECT_NE(xml.find("Name=\"SPACE\""), std::string::npos);
  EXPECT_NE(xml.find("Name=\"displacement\""), std::string::npos);
  const TetMesh r = readMeshVtu(p);
  EXPECT_TRUE(r.X.isApprox(m.X));
  EXPECT_EQ(r.tets, m.tets);
  EXPECT_EQ(r.labels, m.labels);
  EXPECT_EQ(r.facets.cols(), m.facets.cols());
  MeshFields bad;
  bad.point.push_back({"short", Eigen::MatrixXd::Zero(3, 2)});
  EXPECT_THROW(writeMeshVtu(m, p, bad), OutputError);
  EXPECT_TRUE(readMeshVtu(p).X.isApprox(m.X)) << "failed write must not clobber the file";
}

TEST(MeshIo, FacetsVtpCarriesLabelPairs) {
  const fs::path p = fs::temp_directory_path() / "brainshift_test_facets.vtp";
  writeFacetsVtp(twoTets(), p);
  const std::string xml = slurp(p);
  EXPECT_NE(xml.find("Name=\"labels\""), std::string::npos);
  EXPECT_NE(xml.find("NumberOfComponents=\"2\""), std::string::npos);
}

TEST(MeshIo, MissingOrCorruptMeshIsAnInputError) {
  EXPECT_THROW(readMeshVtu("/nonexistent/mesh.vtu"), InputError);
  const fs::path p = fs::temp_directory_path() / "brainshift_test_corrupt.vtu";
  std::ofstream(p) << "<VTKFile type=\"UnstructuredGrid\"><garbage";
  EXPECT_THROW(readMeshVtu(p), InputError);
}
