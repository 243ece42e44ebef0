#include "mesh/surface_io.h"

#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkPolyData.h>
#include <vtkPoints.h>
#include <vtkSTLReader.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTriangleFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtksys/SystemTools.hxx>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <string>

#include "core/error.h"
#include "core/input_file.h"
#include "mesh/legacy_vtk_reader.h"

namespace brainshift {
namespace {

// A vtkPolyData of what a legacy .vtk file holds (parsed by readLegacyVtkPolyData, not VTK).
vtkSmartPointer<vtkPolyData> toPolyData(const LegacyPolyData& legacy) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(legacy.points.size() / 3));
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i)
    points->SetPoint(i, &legacy.points[3 * static_cast<std::size_t>(i)]);
  pd->SetPoints(points);
  auto cells = [](const std::vector<std::vector<std::int64_t>>& list) {
    vtkNew<vtkCellArray> a;
    std::vector<vtkIdType> ids;
    for (const auto& cell : list) {
      ids.assign(cell.begin(), cell.end());
      a->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
    }
    return vtkSmartPointer<vtkCellArray>(a);
  };
  pd->SetPolys(cells(legacy.polygons));
  pd->SetStrips(cells(legacy.strips));
  return pd;
}

// Refuses an STL file that is cut short, which vtkSTLReader reads as part of a surface
// without an error. Binary (as vtkSTLReader decides it, from the first bytes): the file
// size must be 80 + 4 + 50 × the triangle count in its header. ASCII: the last solid must
// be closed by "endsolid".
void checkStlComplete(const std::filesystem::path& path) {
  const std::uintmax_t size = std::filesystem::file_size(path);
  if (vtksys::SystemTools::DetectFileType(path.c_str()) == vtksys::SystemTools::FileTypeText) {
    std::ifstream in(path, std::ios::binary);
    const std::uintmax_t tail = std::min<std::uintmax_t>(size, 4096);
    in.seekg(static_cast<std::streamoff>(size - tail));
    std::string end(tail, '\0');
    in.read(end.data(), static_cast<std::streamsize>(tail));
    std::transform(end.begin(), end.end(), end.begin(), [](unsigned char c) { return std::tolower(c); });
    const auto last = end.find_last_not_of(" \t\r\n");
    const auto line = last == std::string::npos ? std::string::npos : end.find_last_of('\n', last);
    const std::string lastLine = last == std::string::npos ? "" : end.substr(line == std::string::npos ? 0 : line + 1);
    if (lastLine.find_first_not_of(" \t") == std::string::npos ||
        lastLine.compare(lastLine.find_first_not_of(" \t"), 8, "endsolid") != 0)
      throw InputError(path.string() + ": ASCII STL is truncated: its last solid has no 'endsolid'");
    return;
  }
  unsigned char head[84];
  std::ifstream in(path, std::ios::binary);
  if (size < 84 || !in.read(reinterpret_cast<char*>(head), 84))
    throw InputError(path.string() + ": binary STL is truncated: " + std::to_string(size) +
                     " bytes, shorter than its 84-byte header");
  std::uint32_t n;
  std::memcpy(&n, head + 80, 4);  // little-endian, as the format and vtkSTLReader have it
  const std::uintmax_t expected = 84 + 50 * static_cast<std::uintmax_t>(n);
  if (size != expected)
    throw InputError(path.string() + ": binary STL size mismatch: its header says " + std::to_string(n) +
                     " triangles (" + std::to_string(expected) + " bytes), the file has " + std::to_string(size) +
                     " bytes");
}

// Refuses polygons that reference a point outside [0, points) and points with a NaN or
// infinite coordinate: VTK's readers pass both through, and the filters after them would
// index out of bounds or spread NaN into the registration.
void checkPolyData(vtkPolyData& pd, const std::filesystem::path& path) {
  const vtkIdType np = pd.GetNumberOfPoints();
  for (vtkIdType i = 0; i < np; ++i) {
    double p[3];
    pd.GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(path.string() + ": point " + std::to_string(i) + " has a non-finite coordinate");
  }
  for (vtkCellArray* cells : {pd.GetPolys(), pd.GetStrips()}) {
    if (!cells) continue;
    const char* what = cells == pd.GetPolys() ? "polygon " : "triangle strip ";
    vtkIdType npts;
    const vtkIdType* ids;
    vtkIdType c = 0;
    for (cells->InitTraversal(); cells->GetNextCell(npts, ids); ++c)
      for (vtkIdType k = 0; k < npts; ++k)
        if (ids[k] < 0 || ids[k] >= np)
          throw InputError(path.string() + ": " + what + std::to_string(c) + " references point " +
                           std::to_string(ids[k]) + ", outside 0.." + std::to_string(np - 1) + " (" +
                           std::to_string(np) + " points)");
  }
}

}  // namespace

TriangleSurface readSurface(const std::filesystem::path& path, SurfaceSpace space) {
  requireInputFile(path, "surface");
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
    const LegacyPolyData legacy = readLegacyVtkPolyData(path);
    pd = toPolyData(legacy);
    ras = legacy.title.find("SPACE=RAS") != std::string::npos;  // Slicer's tag on the title line
  } else if (ext == ".stl") {
    checkStlComplete(path);
    vtkNew<vtkSTLReader> r;
    r->SetFileName(path.c_str());
    r->Update();
    pd = r->GetOutput();
  } else {
    throw InputError("unsupported surface extension '" + ext + "' (use .vtk, .vtp or .stl): " + path.string());
  }
  if (space != SurfaceSpace::FromFile) ras = space == SurfaceSpace::RAS;
  if (!pd || pd->GetNumberOfPolys() == 0) throw InputError("surface has no polygons: " + path.string());
  checkPolyData(*pd, path);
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
