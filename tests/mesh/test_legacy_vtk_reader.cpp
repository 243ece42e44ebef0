// The legacy .vtk parser against files written by VTK's own vtkPolyDataWriter (an independent
// writer: ASCII and BINARY, file versions 4.2 and 5.1), and against files that lie.
#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataWriter.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/legacy_vtk_reader.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() /
                     (std::string("brainshift_test_legacy_vtk_") + info->test_suite_name() + "_" + info->name());
  fs::create_directories(d);
  return d / name;
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

void expectInputError(const fs::path& file, const std::string& what) {
  try {
    readLegacyVtkPolyData(file);
    FAIL() << "expected an InputError for " << file;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

// Points with non-round coordinates, two triangles and a quad, a strip, a line and a vertex
// (skipped), point normals and a field array (attributes the parser must step over).
struct Sample {
  std::vector<double> points{0.125, -3.5, 7.0, 10.0 / 3.0, 0.0, 1e-3, -2.25, 4.75, 0.5, 1.0, 1.0, 1.0, 5.5, -6.5, 7.5};
  std::vector<std::vector<std::int64_t>> polygons{{0, 1, 2}, {2, 1, 3}, {0, 1, 3, 4}};
  std::vector<std::vector<std::int64_t>> strips{{0, 2, 1, 4}};
};

vtkNew<vtkPolyData> samplePolyData(const Sample& s) {
  vtkNew<vtkPolyData> pd;
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (std::size_t i = 0; i < s.points.size(); i += 3) pts->InsertNextPoint(&s.points[i]);
  pd->SetPoints(pts);
  auto cells = [](const std::vector<std::vector<std::int64_t>>& list) {
    vtkNew<vtkCellArray> a;
    for (const auto& c : list) {
      std::vector<vtkIdType> ids(c.begin(), c.end());
      a->InsertNextCell(vtkIdType(ids.size()), ids.data());
    }
    return a;
  };
  pd->SetPolys(cells(s.polygons));
  pd->SetStrips(cells(s.strips));
  pd->SetLines(cells({{0, 4}}));
  pd->SetVerts(cells({{3}}));
  vtkNew<vtkFloatArray> normals;
  normals->SetNumberOfComponents(3);
  for (int i = 0; i < 5; ++i) normals->InsertNextTuple3(0, 0, 1);
  normals->SetName("Normals");
  pd->GetPointData()->SetNormals(normals);
  vtkNew<vtkDoubleArray> field;
  field->SetName("quality");
  field->InsertNextValue(0.5);
  field->InsertNextValue(2.5);
  pd->GetFieldData()->AddArray(field);
  return pd;
}

}  // namespace

class VtkWrittenFile : public ::testing::TestWithParam<std::tuple<bool, int>> {};

TEST_P(VtkWrittenFile, ReadsBackThePointsPolygonsAndStripsVtkWrote) {
  const auto [binary, version] = GetParam();
  const Sample s;
  const fs::path file = scratch(std::string(binary ? "binary" : "ascii") + std::to_string(version) + ".vtk");
  vtkNew<vtkPolyDataWriter> w;
  w->SetInputData(samplePolyData(s));
  w->SetFileName(file.c_str());
  w->SetHeader("surface SPACE=RAS");
  if (binary) w->SetFileTypeToBinary();
  w->SetFileVersion(version);
  ASSERT_EQ(w->Write(), 1);
  const LegacyPolyData pd = readLegacyVtkPolyData(file);
  EXPECT_NE(pd.title.find("SPACE=RAS"), std::string::npos) << pd.title;
  ASSERT_EQ(pd.points.size(), s.points.size());
  for (std::size_t i = 0; i < s.points.size(); ++i)
    EXPECT_NEAR(pd.points[i], s.points[i], binary ? 0.0 : 1e-9 * (1 + std::abs(s.points[i]))) << i;
  EXPECT_EQ(pd.polygons, s.polygons);
  EXPECT_EQ(pd.strips, s.strips);
}

INSTANTIATE_TEST_SUITE_P(AsciiBinaryVersions, VtkWrittenFile,
                         ::testing::Combine(::testing::Bool(),
                                            ::testing::Values(int(vtkPolyDataWriter::VTK_LEGACY_READER_VERSION_4_2),
                                                              int(vtkPolyDataWriter::VTK_LEGACY_READER_VERSION_5_1))));

// The input tests/fuzz found: a byte that is no number where POLYGONS data starts crashed
// VTK's own reader (null stream in vtkDataReader::ReadString).
TEST(LegacyVtk, NonNumberInCellDataIsAnInputErrorNamingTheSection) {
  const fs::path f = scratch("bad_token.vtk");
  spit(f, "# vtk DataFile Version 4.2\nSPACE=RAS\nASCII\nDATASET POLYDATA\nPOINTS 4 float\n0 0 0\n10 0 0\n"
          "0 10 0\n0 0 10\nPOLYGONS 4 16\n\xd5 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  expectInputError(f, "POLYGONS");
}

TEST(LegacyVtk, CountsLargerThanTheFileAreRefusedBeforeAllocating) {
  const fs::path points = scratch("points.vtk"), cells = scratch("cells.vtk"), binary = scratch("binary.vtk");
  spit(points, "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 1000000000 float\n0 0 0\n");
  expectInputError(points, "room for");
  spit(cells, "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n"
              "POLYGONS 2 8\n3 0 1 2\n9 0 1 2\n");
  expectInputError(cells, "cell 1 runs past");
  spit(binary, std::string("# vtk DataFile Version 3.0\nt\nBINARY\nDATASET POLYDATA\nPOINTS 3 float\n") +
                   std::string(35, '\0'));
  expectInputError(binary, "cut short");
}

TEST(LegacyVtk, Version5OffsetsMustSpanTheConnectivity) {
  const fs::path f = scratch("offsets.vtk");
  spit(f, "# vtk DataFile Version 5.1\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\n"
          "POLYGONS 2 3\nOFFSETS vtktypeint64\n0 4\nCONNECTIVITY vtktypeint64\n0 1 2\n");
  expectInputError(f, "OFFSETS must run from 0");
}

TEST(LegacyVtk, OtherDatasetsAndFilesAreRefusedByName) {
  const fs::path grid = scratch("grid.vtk"), text = scratch("text.vtk");
  spit(grid, "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 0 float\n");
  expectInputError(grid, "not POLYDATA");
  spit(text, "hello\n");
  expectInputError(text, "first line");
}
