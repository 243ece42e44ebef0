#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "core/error.h"
#include "mesh/surface_io.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {

// A directory per test: CTest runs tests in parallel processes.
fs::path scratch(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() /
                     (std::string("brainshift_test_surface_io_") + info->test_suite_name() + "_" + info->name());
  fs::create_directories(d);
  return d / name;
}

// The InputError readSurface(file) throws, which must name the file and contain `what`.
void expectInputError(const fs::path& file, const std::string& what) {
  try {
    readSurface(file);
    FAIL() << "expected an InputError for " << file;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

// The four faces of a tetrahedron, each triangle stored alone (as STL does).
const float kTet[4][3][3] = {{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}},
                             {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}},
                             {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                             {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

std::string binaryStl() {
  std::string b(80, ' ');
  b.replace(0, 13, "binary tetra ");
  const std::uint32_t n = 4;
  b.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : kTet) {
    const float normal[3] = {0, 0, 0};
    b.append(reinterpret_cast<const char*>(normal), sizeof normal);
    b.append(reinterpret_cast<const char*>(t), sizeof t);
    b.append(2, '\0');
  }
  return b;
}

std::string asciiStl(bool closed) {
  std::string s = "solid tetra\n";
  for (const auto& t : kTet) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& v : t)
      s += "      vertex " + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " + std::to_string(v[2]) + "\n";
    s += "    endloop\n  endfacet\n";
  }
  if (closed) s += "endsolid tetra\n";
  return s;
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// One triangle in legacy VTK with the given connectivity.
std::string legacyTriangle(const std::string& ids) {
  return "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 double\n"
         "0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 " + ids + "\n";
}

}  // namespace

TEST(SurfaceIo, CompleteStlFilesReadAsFourTriangles) {
  const fs::path bin = scratch("tet_bin.stl"), txt = scratch("tet_ascii.stl");
  spit(bin, binaryStl());
  spit(txt, asciiStl(true));
  for (const fs::path& p : {bin, txt}) {
    const TriangleSurface s = readSurface(p);
    EXPECT_EQ(s.F.cols(), 4) << p;
    EXPECT_EQ(s.V.cols(), 4) << p;  // duplicate corners merged
  }
}

TEST(SurfaceIo, BinaryStlCutShortIsRefusedWithExpectedAndFoundSizes) {
  const std::string full = binaryStl();
  const fs::path half = scratch("half.stl"), header = scratch("header.stl");
  spit(half, full.substr(0, 84 + 2 * 50));
  spit(header, full.substr(0, 60));
  expectInputError(half, "header says 4 triangles (284 bytes), the file has 184 bytes");
  expectInputError(header, "truncated");
}

TEST(SurfaceIo, AsciiStlWithoutEndsolidIsRefused) {
  const fs::path open = scratch("open.stl");
  spit(open, asciiStl(false));
  expectInputError(open, "endsolid");
}

TEST(SurfaceIo, TriangleReferencingAMissingPointIsRefused) {
  const fs::path vtk = scratch("bad_index.vtk"), negative = scratch("negative_index.vtk"), vtp = scratch("bad_index.vtp");
  spit(vtk, legacyTriangle("0 1 7"));
  spit(negative, legacyTriangle("0 -1 2"));
  spit(vtp,
       "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       "<PolyData><Piece NumberOfPoints=\"3\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
       "NumberOfPolys=\"1\">\n<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">"
       "0 0 0 1 0 0 0 1 0</DataArray></Points>\n<Polys><DataArray type=\"Int64\" Name=\"connectivity\" "
       "format=\"ascii\">0 3 2</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">3"
       "</DataArray></Polys>\n</Piece></PolyData></VTKFile>\n");
  expectInputError(vtk, "polygon 0 references point 7, outside 0..2");
  expectInputError(negative, "references point -1");
  expectInputError(vtp, "polygon 0 references point 3");
  spit(vtk, legacyTriangle("0 1 2"));
  EXPECT_EQ(readSurface(vtk).F.cols(), 1);
}

TEST(SurfaceIo, NonFiniteCoordinateIsRefusedNamingThePoint) {
  const fs::path p = scratch("nan.vtk");
  std::string b = "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET POLYDATA\nPOINTS 3 float\n";
  const float xyz[9] = {0, 0, 0, 1, 0, std::numeric_limits<float>::quiet_NaN(), 0, 1, 0};
  for (float v : xyz) {  // legacy binary VTK is big-endian
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    u = __builtin_bswap32(u);
    b.append(reinterpret_cast<const char*>(&u), 4);
  }
  b += "\nPOLYGONS 1 4\n";
  for (std::int32_t v : {3, 0, 1, 2}) {
    const std::uint32_t u = __builtin_bswap32(static_cast<std::uint32_t>(v));
    b.append(reinterpret_cast<const char*>(&u), 4);
  }
  b += "\n";
  spit(p, b);
  expectInputError(p, "point 1 has a non-finite coordinate");
}
