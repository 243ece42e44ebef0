#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include "core/error.h"
#include "core/tet_mesh.h"
#include "pipeline/intraop_evidence.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {

// One tet, its apex (0, 0, 10) facing +z.
TetMesh oneTet() {
  TetMesh m;
  m.X.resize(3, 4);
  m.X << 0, 10, 0, 0,  //
      0, 0, 10, 0,     //
      0, 0, 0, 10;
  m.tets.resize(4, 1);
  m.tets.col(0) << 0, 1, 2, 3;
  if (tetVolume(m, 0) < 0) std::swap(m.tets(2, 0), m.tets(3, 0));
  m.labels = Eigen::VectorXi::Constant(1, 1);
  computeBoundaryFacets(m);
  return m;
}

// A square at z = 12 over the tet facing +z, and with `reversed` also its reversed copy.
fs::path square(const std::string& name, bool reversed) {
  const fs::path p = fs::temp_directory_path() / ("brainshift_test_intraop_evidence_" + name);
  std::ofstream f(p);
  f << "# vtk DataFile Version 3.0\nsquare\nASCII\nDATASET POLYDATA\nPOINTS 4 double\n"
       "-5 -5 12 15 -5 12 15 15 12 -5 15 12\n";
  if (reversed)
    f << "POLYGONS 4 16\n3 0 1 2\n3 0 2 3\n3 0 2 1\n3 0 3 2\n";
  else
    f << "POLYGONS 2 8\n3 0 1 2\n3 0 2 3\n";
  return p;
}

}  // namespace

TEST(IntraopEvidence, SurfaceWithItsReversedCopyIsRefusedAlongTheMeanNormal) {
  const TetMesh mesh = oneTet();
  EvidenceOptions opt;
  opt.maxProjectionMm = 5;  // the apex only, 2 mm below the square
  IntraopEvidence ev;
  ev.surface = square("single.vtk", false);
  EXPECT_EQ(evidenceLoads(ev, mesh, opt).surfaceNodes, 1);
  ev.surface = square("doubled.vtk", true);
  try {
    evidenceLoads(ev, mesh, opt);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(ev.surface.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("orientations cancel"), std::string::npos) << e.what();
  }
  // Closest-point projection does not use the normal: the doubled surface still drives nodes.
  opt.projection = SurfaceProjectionMode::ClosestPoint;
  EXPECT_EQ(evidenceLoads(ev, mesh, opt).surfaceNodes, 1);
}
