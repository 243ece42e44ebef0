#pragma once
// Internal to the warp layer: DisplacementImage <-> ITK vector images.
#include <itkImage.h>
#include <itkVector.h>

#include "core/image_grid.h"

namespace brainshift::detail {

template <class P>
using ItkVectorImage = itk::Image<itk::Vector<P, 3>, 3>;

/// Copies `g` onto an ITK image (regions, spacing, origin, direction); does not allocate.
template <class ItkImage>
void setItkGeometry(ItkImage* out, const ImageGeometry& g) {
  typename ItkImage::RegionType region;
  typename ItkImage::SpacingType spacing;
  typename ItkImage::PointType origin;
  typename ItkImage::DirectionType dir;
  for (int a = 0; a < 3; ++a) {
    region.SetSize(a, static_cast<itk::SizeValueType>(g.size[a]));
    spacing[a] = g.spacing[a];
    origin[a] = g.origin[a];
    for (int b = 0; b < 3; ++b) dir(a, b) = g.direction(a, b);
  }
  out->SetRegions(region);
  out->SetSpacing(spacing);
  out->SetOrigin(origin);
  out->SetDirection(dir);
}

/// Geometry of an ITK image (its largest possible region).
template <class ItkImage>
ImageGeometry itkGeometry(const ItkImage* in) {
  ImageGeometry g;
  const auto size = in->GetLargestPossibleRegion().GetSize();
  for (int a = 0; a < 3; ++a) {
    g.size[a] = static_cast<int>(size[a]);
    g.spacing[a] = in->GetSpacing()[a];
    g.origin[a] = in->GetOrigin()[a];
    for (int b = 0; b < 3; ++b) g.direction(a, b) = in->GetDirection()(a, b);
  }
  return g;
}

/// The field as an ITK vector image with component type P (double for transforms).
template <class P>
typename ItkVectorImage<P>::Pointer toItkField(const DisplacementImage& field) {
  auto out = ItkVectorImage<P>::New();
  setItkGeometry(out.GetPointer(), field.geometry);
  out->Allocate();
  auto* buf = out->GetBufferPointer();
  const std::size_t n = field.geometry.voxelCount();
  for (std::size_t v = 0; v < n; ++v)
    for (int c = 0; c < 3; ++c) buf[v][c] = static_cast<P>(field.data[v][c]);
  return out;
}

template <class P>
DisplacementImage fromItkField(const ItkVectorImage<P>* in) {
  DisplacementImage field;
  field.geometry = itkGeometry(in);
  const std::size_t n = field.geometry.voxelCount();
  field.data.resize(n);
  const auto* buf = in->GetBufferPointer();
  for (std::size_t v = 0; v < n; ++v)
    field.data[v] = Eigen::Vector3f(static_cast<float>(buf[v][0]), static_cast<float>(buf[v][1]),
                                    static_cast<float>(buf[v][2]));
  return field;
}

}  // namespace brainshift::detail
