#include "mesh/mesh_io.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "core/atomic_write.h"
#include "core/error.h"

namespace brainshift {
namespace {

vtkNew<vtkPoints> toPoints(const Eigen::Matrix3Xd& X) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(X.cols());
  for (Eigen::Index i = 0; i < X.cols(); ++i) pts->SetPoint(i, X(0, i), X(1, i), X(2, i));
  return pts;
}

void addSpaceLps(vtkDataObject* obj) {
  vtkNew<vtkStringArray> space;
  space->SetName("SPACE");
  space->InsertNextValue("LPS");
  obj->GetFieldData()->AddArray(space);
}

vtkNew<vtkDoubleArray> toArray(const MeshField& f) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(f.name.c_str());
  a->SetNumberOfComponents(static_cast<int>(f.values.rows()));
  a->SetNumberOfTuples(f.values.cols());
  for (Eigen::Index j = 0; j < f.values.cols(); ++j)
    for (Eigen::Index c = 0; c < f.values.rows(); ++c) a->SetComponent(j, static_cast<int>(c), f.values(c, j));
  return a;
}

template <class Writer>
void writeXml(vtkDataObject* data, const std::filesystem::path& path) {
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    vtkNew<Writer> w;
    w->SetFileName(tmp.c_str());
    w->SetInputData(data);
    w->SetDataModeToAppended();
    w->SetCompressorTypeToZLib();
    if (w->Write() != 1) throw OutputError("cannot write " + path.string());
  });
}

}  // namespace

void writeMeshVtu(const TetMesh& mesh, const std::filesystem::path& path, const MeshFields& fields) {
  vtkNew<vtkUnstructuredGrid> ug;
  ug->SetPoints(toPoints(mesh.X));
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(mesh.tetCount(), 4 * mesh.tetCount());
  for (int t = 0; t < mesh.tetCount(); ++t) {
    const vtkIdType ids[4] = {mesh.tets(0, t), mesh.tets(1, t), mesh.tets(2, t), mesh.tets(3, t)};
    cells->InsertNextCell(4, ids);
  }
  ug->SetCells(VTK_TETRA, cells);
  vtkNew<vtkIntArray> label;
  label->SetName("label");
  label->SetNumberOfTuples(mesh.tetCount());
  for (int t = 0; t < mesh.tetCount(); ++t) label->SetValue(t, mesh.labels[t]);
  ug->GetCellData()->AddArray(label);
  for (const auto& f : fields.cell) {
    if (f.values.cols() != mesh.tetCount()) throw OutputError("cell field " + f.name + " has wrong length");
    ug->GetCellData()->AddArray(toArray(f));
  }
  for (const auto& f : fields.point) {
    if (f.values.cols() != mesh.nodeCount()) throw OutputError("point field " + f.name + " has wrong length");
    ug->GetPointData()->AddArray(toArray(f));
  }
  addSpaceLps(ug);
  writeXml<vtkXMLUnstructuredGridWriter>(ug, path);
}

void writeFacetsVtp(const TetMesh& mesh, const std::filesystem::path& path) {
  vtkNew<vtkPolyData> pd;
  pd->SetPoints(toPoints(mesh.X));
  vtkNew<vtkCellArray> tris;
  for (Eigen::Index f = 0; f < mesh.facets.cols(); ++f) {
    const vtkIdType ids[3] = {mesh.facets(0, f), mesh.facets(1, f), mesh.facets(2, f)};
    tris->InsertNextCell(3, ids);
  }
  pd->SetPolys(tris);
  vtkNew<vtkIntArray> labels;
  labels->SetName("labels");
  labels->SetNumberOfComponents(2);
  labels->SetNumberOfTuples(mesh.facets.cols());
  for (Eigen::Index f = 0; f < mesh.facets.cols(); ++f)
    for (int c = 0; c < 2; ++c) labels->SetComponent(f, c, mesh.facetLabels(c, f));
  pd->GetCellData()->AddArray(labels);
  addSpaceLps(pd);
  writeXml<vtkXMLPolyDataWriter>(pd, path);
}

TetMesh readMeshVtu(const std::filesystem::path& path, MeshFields* fields) {
  if (!std::filesystem::is_regular_file(path)) throw InputError("mesh file not found: " + path.string());
  vtkObject::GlobalWarningDisplayOff();  // a corrupt file is reported once, by us, naming it
  vtkNew<vtkXMLUnstructuredGridReader> r;
  if (!r->CanReadFile(path.c_str())) throw InputError("not a readable VTK XML unstructured grid: " + path.string());
  r->SetFileName(path.c_str());
  r->Update();
  vtkUnstructuredGrid* ug = r->GetOutput();
  if (!ug || ug->GetNumberOfCells() == 0 || !ug->GetPoints())
    throw InputError("mesh file has no cells: " + path.string());
  TetMesh mesh;
  const vtkIdType n = ug->GetNumberOfPoints(), m = ug->GetNumberOfCells();
  mesh.X.resize(3, n);
  bool ras = false;
  if (auto* s = vtkStringArray::SafeDownCast(ug->GetFieldData()->GetAbstractArray("SPACE")))
    ras = s->GetNumberOfValues() > 0 && s->GetValue(0) == "RAS";
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    ug->GetPoint(i, p);
    mesh.X.col(i) << (ras ? -p[0] : p[0]), (ras ? -p[1] : p[1]), p[2];
  }
  mesh.tets.resize(4, m);
  mesh.labels.setOnes(m);
  for (vtkIdType c = 0; c < m; ++c) {
    if (ug->GetCellType(c) != VTK_TETRA)
      throw InputError(path.string() + ": cell " + std::to_string(c) + " is not a linear tetrahedron");
    vtkIdType npts;
    const vtkIdType* ids;
    ug->GetCellPoints(c, npts, ids);
    for (int a = 0; a < 4; ++a) mesh.tets(a, c) = static_cast<int>(ids[a]);
  }
  if (auto* lab = ug->GetCellData()->GetArray("label"))
    for (vtkIdType c = 0; c < m; ++c) mesh.labels[c] = static_cast<int>(lab->GetComponent(c, 0));
  computeBoundaryFacets(mesh);
  if (fields) {
    auto take = [&](vtkDataSetAttributes* data, std::vector<MeshField>& out, bool points) {
      for (int k = 0; k < data->GetNumberOfArrays(); ++k) {
        vtkDataArray* a = data->GetArray(k);
        if (!a || !a->GetName()) continue;
        MeshField f{a->GetName(), Eigen::MatrixXd(a->GetNumberOfComponents(), a->GetNumberOfTuples())};
        for (vtkIdType t = 0; t < a->GetNumberOfTuples(); ++t)
          for (int c = 0; c < a->GetNumberOfComponents(); ++c) f.values(c, t) = a->GetComponent(t, c);
        if (points && ras && f.values.rows() == 3) f.values.topRows(2) *= -1;  // vectors RAS → LPS
        out.push_back(std::move(f));
      }
    };
    take(ug->GetPointData(), fields->point, true);
    take(ug->GetCellData(), fields->cell, false);
  }
  return mesh;
}

const Eigen::MatrixXd& pointField(const MeshFields& fields, const std::string& name, const std::string& source) {
  for (const auto& f : fields.point)
    if (f.name == name) return f.values;
  throw InputError(source + ": no point data array '" + name + "'");
}

}  // namespace brainshift
