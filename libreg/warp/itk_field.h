#pragma once
// Internal to the warp layer: DisplacementImage <-> ITK vector images.
#include <itkImage.h>
#include <itkVector.h>

#include "core/image_grid.h"
#include "image/itk_bridge.h"

namespace brainshift::detail {

template <class P>
using ItkVectorImage = itk::Image<itk::Vector<P, 3>, 3>;

// setItkGeometry / itkGeometry: image/itk_bridge.h.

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
