#include "mesh/surface_mesher.h"

#include <tetgen.h>
#include <vtkCleanPolyData.h>
#include <vtkFeatureEdges.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataReader.h>
#include <vtkSTLReader.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTriangleFilter.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <cstdio>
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

vtkSmartPointer<vtkPolyData> readSurface(const std::filesystem::path& path, bool& ras) {
  const std::string ext = path.extension().string();
  vtkSmartPointer<vtkPolyData> pd;
  ras = false;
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
    throw InputError("--surface: unsupported extension '" + ext + "' (use .vtk, .vtp or .stl): " +
                     path.string());
  }
  return pd;
}

}  // namespace

TetMesh meshSurfaceFile(const std::filesystem::path& path, const SurfaceMeshOptions& opt) {
  if (!std::filesystem::is_regular_file(path)) throw InputError("surface file not found: " + path.string());
  if (!(opt.sizeMm > 0)) throw InputError("--size-mm must be > 0");
  bool ras = false;
  auto raw = readSurface(path, ras);
  if (opt.space != SurfaceSpace::FromFile) ras = opt.space == SurfaceSpace::RAS;
  if (!raw || raw->GetNumberOfPolys() == 0) throw InputError("surface has no polygons: " + path.string());
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputData(raw);
  vtkNew<vtkCleanPolyData> clean;  // merge duplicate points (STL stores each triangle alone)
  clean->SetInputConnection(tri->GetOutputPort());
  clean->Update();
  vtkPolyData* pd = clean->GetOutput();
  vtkNew<vtkFeatureEdges> edges;  // boundary or non-manifold edges mean "not closed"
  edges->SetInputData(pd);
  edges->BoundaryEdgesOn();
  edges->NonManifoldEdgesOn();
  edges->FeatureEdgesOff();
  edges->ManifoldEdgesOff();
  edges->Update();
  if (edges->GetOutput()->GetNumberOfCells() > 0)
    throw InputError("surface is not closed (" + std::to_string(edges->GetOutput()->GetNumberOfCells()) +
                     " open or non-manifold edges): " + path.string());

  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(pd->GetNumberOfPoints());
  in.pointlist = new REAL[3 * in.numberofpoints];
  for (int i = 0; i < in.numberofpoints; ++i) {
    double p[3];
    pd->GetPoint(i, p);
    in.pointlist[3 * i + 0] = ras ? -p[0] : p[0];
    in.pointlist[3 * i + 1] = ras ? -p[1] : p[1];
    in.pointlist[3 * i + 2] = p[2];
  }
  in.numberoffacets = static_cast<int>(pd->GetNumberOfPolys());
  in.facetlist = new tetgenio::facet[in.numberoffacets];
  in.facetmarkerlist = nullptr;
  vtkCellArray* polys = pd->GetPolys();
  polys->InitTraversal();
  vtkIdType npts;
  const vtkIdType* ids;
  for (int f = 0; polys->GetNextCell(npts, ids); ++f) {
    tetgenio::facet& fc = in.facetlist[f];
    tetgenio::init(&fc);
    fc.numberofpolygons = 1;
    fc.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&fc.polygonlist[0]);
    fc.polygonlist[0].numberofvertices = 3;
    fc.polygonlist[0].vertexlist = new int[3];
    for (int c = 0; c < 3; ++c) fc.polygonlist[0].vertexlist[c] = static_cast<int>(ids[c]);
  }
  // p: PLC, q: quality (radius-edge/min dihedral), a: max volume, Q: quiet, z: 0-based.
  const double maxVol = std::pow(opt.sizeMm, 3) / (6.0 * std::sqrt(2.0));
  char sw[128];
  std::snprintf(sw, sizeof sw, "pq%.3f/%.3fa%.6fQz", opt.radiusEdgeRatio, opt.minDihedralDeg, maxVol);
  try {
    tetrahedralize(sw, &in, &out);
  } catch (...) {
    throw InputError("TetGen failed on surface (self-intersecting or degenerate?): " + path.string());
  }
  if (out.numberoftetrahedra == 0) throw InputError("TetGen produced no tetrahedra from " + path.string());

  TetMesh mesh;
  mesh.X = Eigen::Map<Eigen::Matrix3Xd>(out.pointlist, 3, out.numberofpoints);
  mesh.tets = Eigen::Map<Eigen::Matrix4Xi>(out.tetrahedronlist, 4, out.numberoftetrahedra);
  mesh.labels.setConstant(out.numberoftetrahedra, opt.label);
  for (Eigen::Index c = 0; c < mesh.tets.cols(); ++c)
    if (tetVolume(mesh, static_cast<int>(c)) < 0) std::swap(mesh.tets(2, c), mesh.tets(3, c));
  computeBoundaryFacets(mesh);
  return mesh;
}

}  // namespace brainshift
