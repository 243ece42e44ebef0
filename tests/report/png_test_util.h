#pragma once
// Reading back the PNG figures in tests.
#include <itkImageFileReader.h>
#include <itkPNGImageIO.h>
#include <itkRGBPixel.h>

#include <Eigen/Core>
#include <filesystem>

#include "report/figures.h"

namespace brainshift::test {

using Png = itk::Image<itk::RGBPixel<unsigned char>, 2>;

inline Png::Pointer readPng(const std::filesystem::path& p) {
  auto reader = itk::ImageFileReader<Png>::New();
  reader->SetImageIO(itk::PNGImageIO::New());
  reader->SetFileName(p.string());
  reader->Update();
  return reader->GetOutput();
}

inline Rgb at(const Png* png, int x, int y) {
  const auto p = png->GetPixel({{x, y}});
  return {p[0], p[1], p[2]};
}

// True when a pixel of colour `c` lies within `r` pixels of (x, y).
inline bool colourNear(const Png* png, const Eigen::Vector2i& xy, const Rgb& c, int r = 1) {
  const auto size = png->GetLargestPossibleRegion().GetSize();
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int x = xy.x() + dx, y = xy.y() + dy;
      if (x >= 0 && y >= 0 && x < static_cast<int>(size[0]) && y < static_cast<int>(size[1]) && at(png, x, y) == c)
        return true;
    }
  return false;
}

}  // namespace brainshift::test
