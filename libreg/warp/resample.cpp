#include "warp/resample.h"

#include <itkBSplineInterpolateImageFunction.h>
#include <itkDisplacementFieldTransform.h>
#include <itkLinearInterpolateImageFunction.h>
#include <itkNearestNeighborInterpolateImageFunction.h>
#include <itkResampleImageFilter.h>
#include <itkVectorNearestNeighborInterpolateImageFunction.h>

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "core/error.h"
#include "warp/huge_pages.h"
#include "warp/itk_field.h"

namespace brainshift {
namespace {

template <class T>
void checkInputs(const Image<T>& moving, const DisplacementImage& field, const char* what) {
  if (moving.data.size() != moving.geometry.voxelCount() || moving.data.empty())
    throw InputError(std::string(what) + ": moving image is empty or its data does not match its geometry");
  if (field.data.size() != field.geometry.voxelCount() || field.data.empty())
    throw InputError(std::string(what) + ": displacement field is empty or its data does not match its geometry");
}

// Wraps `data` as an ITK image without copying; ITK only reads a filter's input.
template <class Pixel>
typename itk::Image<Pixel, 3>::Pointer wrapForItk(const ImageGeometry& g, const Pixel* data) {
  auto img = itk::Image<Pixel, 3>::New();
  detail::setItkGeometry(img.GetPointer(), g);
  img->GetPixelContainer()->SetImportPointer(const_cast<Pixel*>(data), g.voxelCount(), false);
  return img;
}

// out(x) = moving(x + d(x)) for every voxel centre x of the field's grid. The transform
// maps output (intraop) points to input (preop) points, which is exactly ITK's
// resampling convention and the convention of our fields.
template <class T, class Interpolator>
Image<T> resampleWith(const Image<T>& moving, const DisplacementImage& field, Interpolator* interpolator,
                      T defaultValue) {
  using ItkImage = itk::Image<T, 3>;
  using FieldPixel = itk::Vector<double, 3>;
  const std::size_t n = field.geometry.voxelCount();
  // The transform wants double vectors: convert into huge-page-backed storage, in parallel.
  std::vector<FieldPixel> fieldData;
  detail::assignHuge(fieldData, n, FieldPixel(0.0));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t v = 0; v < static_cast<std::ptrdiff_t>(n); ++v)
    for (int c = 0; c < 3; ++c) fieldData[v][c] = field.data[v][c];
  auto transform = itk::DisplacementFieldTransform<double, 3>::New();
  transform->SetDisplacementField(wrapForItk(field.geometry, fieldData.data()));
  // The output grid is the field's grid, so the transform is only ever evaluated at field
  // voxel centres: nearest-neighbour lookup returns d there exactly, at a fraction of the
  // cost of the default trilinear blend.
  transform->SetInterpolator(
      itk::VectorNearestNeighborInterpolateImageFunction<itk::Image<FieldPixel, 3>, double>::New());
  auto filter = itk::ResampleImageFilter<ItkImage, ItkImage, double, double>::New();
  filter->SetInput(wrapForItk(moving.geometry, moving.data.data()));
  filter->SetTransform(transform);
  filter->SetInterpolator(interpolator);
  filter->SetDefaultPixelValue(defaultValue);
  filter->SetOutputParametersFromImage(transform->GetDisplacementField());
  try {
    filter->Update();
  } catch (const itk::ExceptionObject& e) {
    throw InputError(std::string("resampling failed: ") + e.GetDescription());
  }
  Image<T> out;
  out.geometry = field.geometry;
  detail::assignHuge(out.data, n, T{});
  const T* buf = filter->GetOutput()->GetBufferPointer();
  std::copy(buf, buf + n, out.data.begin());
  return out;
}

}  // namespace

ScalarImage resampleImage(const ScalarImage& moving, const DisplacementImage& field, Interpolation interpolation,
                          float defaultValue) {
  checkInputs(moving, field, "resampleImage");
  using ItkImage = itk::Image<float, 3>;
  if (interpolation == Interpolation::BSpline) {
    auto interp = itk::BSplineInterpolateImageFunction<ItkImage, double, double>::New();
    interp->SetSplineOrder(3);
    return resampleWith(moving, field, interp.GetPointer(), defaultValue);
  }
  auto interp = itk::LinearInterpolateImageFunction<ItkImage, double>::New();
  return resampleWith(moving, field, interp.GetPointer(), defaultValue);
}

LabelImage resampleLabels(const LabelImage& moving, const DisplacementImage& field) {
  checkInputs(moving, field, "resampleLabels");
  auto interp = itk::NearestNeighborInterpolateImageFunction<itk::Image<Label, 3>, double>::New();
  return resampleWith(moving, field, interp.GetPointer(), Label{0});
}

}  // namespace brainshift
