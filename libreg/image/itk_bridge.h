#pragma once
// Internal to the image layer: conversions between plain images and ITK images.
#include <itkImage.h>
#include <itkMacro.h>

#include <filesystem>
#include <mutex>
#include <string>

#include "core/image_grid.h"

namespace brainshift::detail {

/// Registers the NRRD, NIfTI and MetaImage IO factories once.
void registerImageIO();

/// Held (for a .nrrd/.nhdr path; unlocked otherwise) around every ITK read and write of a
/// NRRD file: teem, ITK's NRRD library, keeps its error messages (biff) in process-wide,
/// unsynchronised state (teem is not thread-safe), which two NRRD reads or writes failing at
/// once — concurrent writers on a full disk, concurrent reads of corrupt inputs — would share.
std::unique_lock<std::mutex> nrrdLock(const std::filesystem::path& path);

/// Refuses (InputError naming the file) voxel data that is shorter than its header promises
/// or fails its gzip/zlib checks, for NIfTI, NRRD and MetaImage files, before ITK reads it.
void checkPayload(const std::filesystem::path& path);

/// An ITK exception's description without ITK's "ITK ERROR: NiftiImageIO(0x55d0…): " prefix
/// (an object address, different on every run, that tells a user nothing).
inline std::string itkReason(const itk::ExceptionObject& e) {
  std::string d = e.GetDescription();
  const std::string tag = "ITK ERROR: ";
  if (d.rfind(tag, 0) == 0) {
    const std::size_t close = d.find("): ", tag.size());
    const std::size_t open = d.find("(0x", tag.size());
    d = open != std::string::npos && close != std::string::npos && open < close ? d.substr(close + 3) : d.substr(tag.size());
  }
  return d;
}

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

template <class T>
typename itk::Image<T, 3>::Pointer toItk(const Image<T>& img) {
  auto out = itk::Image<T, 3>::New();
  setItkGeometry(out.GetPointer(), img.geometry);
  out->Allocate();
  std::copy(img.data.begin(), img.data.end(), out->GetBufferPointer());
  return out;
}

template <class T>
Image<T> fromItk(const itk::Image<T, 3>* in) {
  Image<T> img;
  img.geometry = itkGeometry(in);
  img.data.assign(in->GetBufferPointer(), in->GetBufferPointer() + img.geometry.voxelCount());
  return img;
}

}  // namespace brainshift::detail
