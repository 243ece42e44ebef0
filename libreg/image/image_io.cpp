#include "image/image_io.h"

#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>
#include <itkMetaImageIOFactory.h>
#include <itkNiftiImageIOFactory.h>
#include <itkNrrdImageIOFactory.h>

#include <cmath>
#include <limits>
#include <mutex>

#include "core/atomic_write.h"
#include "core/error.h"
#include "image/itk_bridge.h"

namespace brainshift {
namespace detail {

void registerImageIO() {
  static std::once_flag once;
  std::call_once(once, [] {
    itk::NrrdImageIOFactory::RegisterOneFactory();
    itk::NiftiImageIOFactory::RegisterOneFactory();
    itk::MetaImageIOFactory::RegisterOneFactory();
  });
}

}  // namespace detail

namespace {

using IOComponent = itk::IOComponentEnum;

// Opens the header and checks what every image input needs: exists, readable, 3-D, scalar,
// non-empty. Returns the IO object (its component type decides label/scalar handling).
itk::ImageIOBase::Pointer inspect(const std::filesystem::path& path) {
  detail::registerImageIO();
  if (!std::filesystem::is_regular_file(path)) throw InputError("image file not found: " + path.string());
  auto io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::CommonEnums::IOFileMode::ReadMode);
  if (!io)
    throw InputError("cannot read image (unknown format or corrupt header): " + path.string());
  try {
    io->SetFileName(path.string());
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    throw InputError("cannot read image header of " + path.string() + ": " + e.GetDescription());
  }
  if (io->GetNumberOfDimensions() != 3)
    throw InputError(path.string() + ": expected a 3-D image, found " +
                     std::to_string(io->GetNumberOfDimensions()) + "-D");
  if (io->GetNumberOfComponents() != 1)
    throw InputError(path.string() + ": expected a scalar image, found " +
                     std::to_string(io->GetNumberOfComponents()) + " components per voxel");
  for (unsigned a = 0; a < 3; ++a)
    if (io->GetDimensions(a) == 0) throw InputError(path.string() + ": image is empty (zero size)");
  return io;
}

template <class T>
Image<T> readAs(const std::filesystem::path& path) {
  using ItkImage = itk::Image<T, 3>;
  auto reader = itk::ImageFileReader<ItkImage>::New();
  reader->SetFileName(path.string());
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    throw InputError("cannot read image data of " + path.string() + " (truncated or corrupt?): " +
                     e.GetDescription());
  }
  return detail::fromItk<T>(reader->GetOutput());
}

template <class T>
void writeAs(const Image<T>& img, const std::filesystem::path& path) {
  detail::registerImageIO();
  if (img.data.size() != img.geometry.voxelCount() || img.data.empty())
    throw OutputError("refusing to write an empty or inconsistent image to " + path.string());
  auto itkImg = detail::toItk(img);
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    auto writer = itk::ImageFileWriter<itk::Image<T, 3>>::New();
    writer->SetFileName(tmp.string());
    writer->SetInput(itkImg);
    writer->SetUseCompression(true);
    try {
      writer->Update();
    } catch (const itk::ExceptionObject& e) {
      throw OutputError("cannot write image " + path.string() + ": " + e.GetDescription());
    }
  });
}

}  // namespace

ScalarImage readScalarImage(const std::filesystem::path& path) {
  inspect(path);
  ScalarImage img = readAs<float>(path);
  for (float v : img.data)
    if (!std::isfinite(v)) throw InputError(path.string() + ": image contains NaN or Inf values");
  return img;
}

LabelImage readLabelImage(const std::filesystem::path& path) {
  const auto io = inspect(path);
  const auto ct = io->GetComponentType();
  if (ct == IOComponent::FLOAT || ct == IOComponent::DOUBLE)
    throw InputError(path.string() + ": wrong pixel type for a labelmap (" +
                     itk::ImageIOBase::GetComponentTypeAsString(ct) +
                     "); labelmaps must have an integer pixel type");
  const Image<std::int64_t> wide = readAs<std::int64_t>(path);
  LabelImage img;
  img.geometry = wide.geometry;
  img.data.resize(wide.data.size());
  for (std::size_t v = 0; v < wide.data.size(); ++v) {
    const auto x = wide.data[v];
    if (x < 0 || x > std::numeric_limits<Label>::max())
      throw InputError(path.string() + ": label value " + std::to_string(x) +
                       " outside 0..65535");
    img.data[v] = static_cast<Label>(x);
  }
  return img;
}

void writeScalarImage(const ScalarImage& image, const std::filesystem::path& path) {
  writeAs(image, path);
}

void writeLabelImage(const LabelImage& image, const std::filesystem::path& path) {
  writeAs(image, path);
}

}  // namespace brainshift
