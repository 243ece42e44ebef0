#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "core/error.h"
#include "mesh/mesh_quality.h"
#include "mesh/surface_mesher.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {

// Closed triangulated box [0,a]×[0,b]×[0,c] shifted by `shift`, as a legacy VTK file
// whose header line says SPACE=<space>.
fs::path writeBox(const std::string& name, Eigen::Vector3d size, Eigen::Vector3d shift,
                  const std::string& space, bool open = false) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream o(p);
  o << "# vtk DataFile Version 3.0\nSPACE=" << space << "\nASCII\nDATASET POLYDATA\nPOINTS 8 double\n";
  for (int i = 0; i < 8; ++i)
    o << shift[0] + size[0] * (i & 1) << ' ' << shift[1] + size[1] * ((i >> 1) & 1) << ' '
      << shift[2] + size[2] * ((i >> 2) & 1) << '\n';
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const int nq = open ? 5 : 6;
  o << "POLYGONS " << 2 * nq << ' ' << 8 * nq << '\n';
  for (int q = 0; q < nq; ++q) {
    o << "3 " << quads[q][0] << ' ' << quads[q][1] << ' ' << quads[q][2] << '\n';
    o << "3 " << quads[q][0] << ' ' << quads[q][2] << ' ' << quads[q][3] << '\n';
  }
  return p;
}

}  // namespace

TEST(SurfaceMesher, BoxIsFilledExactlyWithPositiveTets) {
  const fs::path p = writeBox("brainshift_box_lps.vtk", {20, 30, 10}, {5, -7, 100}, "LPS");
  SurfaceMeshOptions o;
  o.sizeMm = 4;
  o.label = 5;
  const TetMesh m = meshSurfaceFile(p, o);
  const MeshQuality q = measureQuality(m);
  EXPECT_EQ(q.invalidTets, 0);
  ASSERT_EQ(q.perLabel.size(), 1u);
  EXPECT_NEAR(q.perLabel.at(5).meshMm3, 20.0 * 30 * 10, 1e-6);  // the boundary is kept exactly
  EXPECT_GT(q.tets, 50);                                         // size bound refined it
  EXPECT_GT(q.minDihedralDeg, 5.0);
  EXPECT_NEAR(m.X.row(0).minCoeff(), 5.0, 1e-9);
  EXPECT_NEAR(m.X.row(1).minCoeff(), -7.0, 1e-9);
}

TEST(SurfaceMesher, RasTaggedSurfaceIsConvertedToLps) {
  const fs::path p = writeBox("brainshift_box_ras.vtk", {20, 30, 10}, {5, -7, 100}, "RAS");
  const TetMesh m = meshSurfaceFile(p, SurfaceMeshOptions{});
  EXPECT_NEAR(m.X.row(0).maxCoeff(), -5.0, 1e-9);   // x_LPS = −x_RAS
  EXPECT_NEAR(m.X.row(1).maxCoeff(), 7.0, 1e-9);    // y_LPS = −y_RAS
  EXPECT_NEAR(m.X.row(2).minCoeff(), 100.0, 1e-9);  // z unchanged
  EXPECT_EQ(measureQuality(m).invalidTets, 0);
}

TEST(SurfaceMesher, OpenSurfaceAndBadFilesAreInputErrors) {
  const fs::path open = writeBox("brainshift_box_open.vtk", {20, 30, 10}, {0, 0, 0}, "LPS", true);
  try {
    meshSurfaceFile(open, SurfaceMeshOptions{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(meshSurfaceFile("/nonexistent/s.vtk", SurfaceMeshOptions{}), InputError);
  const fs::path txt = fs::temp_directory_path() / "brainshift_surface.txt";
  std::ofstream(txt) << "x";
  EXPECT_THROW(meshSurfaceFile(txt, SurfaceMeshOptions{}), InputError);
}
