#include "mesh/label_surface.h"

#include <itkImage.h>
#include <itkSmoothingRecursiveGaussianImageFilter.h>
#include <vtkFlyingEdges3D.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include "core/error.h"

namespace brainshift {

TriangleSurface labelSurface(const LabelImage& image, const std::set<Label>& labels, double smoothingMm,
                             const std::string& what) {
  const ImageGeometry& g = image.geometry;
  using Float = itk::Image<float, 3>;
  auto mask = Float::New();
  Float::RegionType region;
  Float::SpacingType spacing;
  for (int a = 0; a < 3; ++a) region.SetSize(a, static_cast<itk::SizeValueType>(g.size[a])), spacing[a] = g.spacing[a];
  mask->SetRegions(region);
  mask->SetSpacing(spacing);  // origin 0, identity direction: "scaled index space"
  mask->Allocate();
  float* m = mask->GetBufferPointer();
  std::size_t inside = 0;
  for (std::size_t i = 0; i < image.data.size(); ++i) inside += (m[i] = labels.count(image.data[i]) ? 1.0f : 0.0f) > 0;
  if (inside == 0) throw InputError(what + ": none of the requested labels is present");
  Float::Pointer smooth = mask;
  if (smoothingMm > 0) {
    auto f = itk::SmoothingRecursiveGaussianImageFilter<Float, Float>::New();
    f->SetInput(mask);
    f->SetSigma(smoothingMm);
    f->Update();
    smooth = f->GetOutput();
  }
  vtkNew<vtkImageData> vimg;
  vimg->SetDimensions(g.size[0], g.size[1], g.size[2]);
  vimg->SetSpacing(g.spacing[0], g.spacing[1], g.spacing[2]);
  vtkNew<vtkFloatArray> values;
  values->SetNumberOfTuples(static_cast<vtkIdType>(image.data.size()));
  const float* s = smooth->GetBufferPointer();
  for (std::size_t i = 0; i < image.data.size(); ++i) values->SetValue(static_cast<vtkIdType>(i), s[i]);
  vimg->GetPointData()->SetScalars(values);
  vtkNew<vtkFlyingEdges3D> fe;
  fe->SetInputData(vimg);
  fe->SetValue(0, 0.5);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  fe->Update();
  vtkPolyData* pd = fe->GetOutput();
  TriangleSurface out;
  out.V.resize(3, pd->GetNumberOfPoints());
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) {
    double p[3];
    pd->GetPoint(i, p);
    out.V.col(i) = g.origin + g.direction * Eigen::Vector3d(p[0], p[1], p[2]);  // scaled index → LPS
  }
  out.F.resize(3, pd->GetNumberOfPolys());
  vtkIdType c = 0;
  pd->GetPolys()->InitTraversal();
  vtkNew<vtkIdList> ids;
  while (pd->GetPolys()->GetNextCell(ids)) {
    if (ids->GetNumberOfIds() != 3) continue;
    for (int k = 0; k < 3; ++k) out.F(k, c) = static_cast<int>(ids->GetId(k));
    ++c;
  }
  out.F.conservativeResize(3, c);
  if (c == 0) throw InputError(what + ": the labels leave no surface to contour");
  return out;
}

}  // namespace brainshift
