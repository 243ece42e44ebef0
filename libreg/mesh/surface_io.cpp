#include "mesh/surface_io.h"

#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkSTLReader.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTriangleFilter.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <map>
#include <string>

#include "core/error.h"

namespace brainshift {
namespace {

// Legacy .vtk files written by Slicer carry "SPACE=RAS|LPS" in their header (2nd) line.
bool legacyHeaderSaysRas(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::getline(in, line);
  return line.find("SPACE=RAS") != std::string::npos;
}

}  // namespace

TriangleSurface readSurface(const std::filesystem::path& path, SurfaceSpace space) {
  if (!std::filesystem::is_regular_file(path)) throw InputError("surface file not found: " + path.string());
  const std::string ext = path.extension().string();
  vtkObject::GlobalWarningDisplayOff();  // a corrupt file is reported once, by us, naming it
  vtkSmartPointer<vtkPolyData> pd;
  bool ras = false;
  if (ext == ".vtp") {
    vtkNew<vtkXMLPolyDataReader> r;
    if (!r->CanReadFile(path.c_str())) throw InputError("not a readable .vtp surface: " + path.string());
    r->SetFileName(path.c_str());
    r->Update();
    pd = r->GetOutput();
    if (auto* s = vtkStringArray::SafeDownCast(pd->GetFieldData()->GetAbstractArray("SPACE")))
      ras = s->GetNumberOfValues() > 0 && s->GetValue(0) == "RAS";
  } else if (ext == ".vtk") {
    vtkNew<vtkPolyDataReader> r;
    r->SetFileName(path.c_str());
    if (!r->IsFilePolyData()) throw InputError("not a legacy VTK polydata surface: " + path.string());
    r->Update();
    pd = r->GetOutput();
    ras = legacyHeaderSaysRas(path);
  } else if (ext == ".stl") {
    vtkNew<vtkSTLReader> r;
    r->SetFileName(path.c_str());
    r->Update();
    pd = r->GetOutput();
  } else {
    throw InputError("unsupported surface extension '" + ext + "' (use .vtk, .vtp or .stl): " + path.string());
  }
  if (space != SurfaceSpace::FromFile) ras = space == SurfaceSpace::RAS;
  if (!pd || pd->GetNumberOfPolys() == 0) throw InputError("surface has no polygons: " + path.string());
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputData(pd);
  vtkNew<vtkCleanPolyData> clean;  // merge duplicate points (STL stores each triangle alone)
  clean->SetInputConnection(tri->GetOutputPort());
  clean->Update();
  vtkPolyData* out = clean->GetOutput();
  TriangleSurface s;
  s.V.resize(3, out->GetNumberOfPoints());
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i) {
    double p[3];
    out->GetPoint(i, p);
    s.V.col(i) << (ras ? -p[0] : p[0]), (ras ? -p[1] : p[1]), p[2];
  }
  s.F.resize(3, out->GetNumberOfPolys());
  vtkCellArray* polys = out->GetPolys();
  polys->InitTraversal();
  vtkIdType npts;
  const vtkIdType* ids;
  for (Eigen::Index f = 0; polys->GetNextCell(npts, ids); ++f)
    for (int c = 0; c < 3; ++c) s.F(c, f) = static_cast<int>(ids[c]);
  if (s.F.cols() == 0) throw InputError("surface has no triangles: " + path.string());
  return s;
}

int countNonManifoldEdges(const TriangleSurface& s) {
  std::map<std::pair<int, int>, int> count;
  for (Eigen::Index f = 0; f < s.F.cols(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = s.F(c, f), b = s.F((c + 1) % 3, f);
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  int bad = 0;
  for (const auto& [e, n] : count) bad += n != 2;
  return bad;
}

}  // namespace brainshift
