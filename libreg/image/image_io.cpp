#include "image/image_io.h"

#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>
#include <itkMetaImageIOFactory.h>
#include <itkNiftiImageIOFactory.h>
#include <itkNrrdImageIOFactory.h>

#include <zlib.h>

#include <Eigen/LU>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <mutex>
#include <vector>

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

bool isNifti(const std::filesystem::path& path) {
  std::string name = path.filename().string();
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
  auto ends = [&](const std::string& e) {
    return name.size() >= e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0;
  };
  return ends(".nii") || ends(".nii.gz");
}

// True when a single-file NIfTI-1/2 image of float32/float64 voxels holds a NaN or Inf. The
// NIfTI reader under ITK silently sets non-finite floats to 0, so they must be found in the
// raw voxel data (zlib reads plain and gzipped files alike).
bool niftiHasNonFinite(const std::filesystem::path& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return false;  // ITK reports unreadable files
  struct Closer {
    gzFile f;
    ~Closer() { gzclose(f); }
  } closer{f};
  unsigned char h[540];
  if (gzread(f, h, 4) != 4) return false;
  std::int32_t size;
  std::memcpy(&size, h, 4);
  const bool swap = size != 348 && size != 540;
  if (swap) size = static_cast<std::int32_t>(__builtin_bswap32(static_cast<std::uint32_t>(size)));
  if (size != 348 && size != 540) return false;
  if (gzread(f, h + 4, static_cast<unsigned>(size - 4)) != size - 4) return false;
  auto get = [&](int at, auto v) {  // field of the header's type, byte order fixed
    std::memcpy(&v, h + at, sizeof v);
    if (swap) std::reverse(reinterpret_cast<unsigned char*>(&v), reinterpret_cast<unsigned char*>(&v) + sizeof v);
    return v;
  };
  const bool v1 = size == 348;
  const int datatype = get(v1 ? 70 : 12, std::int16_t{});
  if (datatype != 16 && datatype != 64) return false;  // only float32 / float64 can hold NaN
  const int bytes = datatype == 16 ? 4 : 8;
  const long long rank = v1 ? get(40, std::int16_t{}) : get(16, std::int64_t{});
  long long count = 1;
  for (long long a = 1; a <= std::min(rank, 7LL); ++a)
    count *= v1 ? get(static_cast<int>(40 + 2 * a), std::int16_t{}) : get(static_cast<int>(16 + 8 * a), std::int64_t{});
  const long long offset = v1 ? static_cast<long long>(get(108, float{})) : get(168, std::int64_t{});
  if (count <= 0 || offset < size || gzseek(f, static_cast<z_off_t>(offset), SEEK_SET) < 0) return false;
  std::vector<unsigned char> buf(1 << 20);
  while (count > 0) {
    const long long n = std::min<long long>(count, static_cast<long long>(buf.size()) / bytes);
    const int got = gzread(f, buf.data(), static_cast<unsigned>(n * bytes));
    if (got <= 0) return false;  // short file: ITK reports it
    for (int k = 0; k + bytes <= got; k += bytes) {
      unsigned char* p = buf.data() + k;
      if (swap) std::reverse(p, p + bytes);
      double v;
      if (bytes == 4) {
        float x;
        std::memcpy(&x, p, 4);
        v = x;
      } else {
        std::memcpy(&v, p, 8);
      }
      if (!std::isfinite(v)) return true;
    }
    count -= got / bytes;
  }
  return false;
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

// Geometry as itk::ImageFileReader sets it from the header (a negative spacing flips its
// axis); a singular direction, which ITK refuses, is an InputError.
ImageGeometry headerGeometry(const itk::ImageIOBase& io, const std::filesystem::path& path) {
  ImageGeometry g;
  for (unsigned a = 0; a < 3; ++a) {
    g.size[a] = static_cast<int>(io.GetDimensions(a));
    g.spacing[a] = io.GetSpacing(a);
    g.origin[a] = io.GetOrigin(a);
    const std::vector<double> axis = io.GetDirection(a);
    for (unsigned b = 0; b < 3; ++b) g.direction(b, a) = axis[b];
    if (g.spacing[a] < 0) g.spacing[a] = -g.spacing[a], g.direction.col(a) *= -1;
  }
  if (g.direction.determinant() == 0) throw InputError(path.string() + ": the direction matrix is singular");
  return g;
}

// Reads a file whose voxels are already of type T straight into the returned image (what
// itk::ImageFileReader does when no conversion is needed, without its buffer and our copy).
template <class T>
Image<T> readNative(itk::ImageIOBase& io, const std::filesystem::path& path) {
  Image<T> img;
  img.geometry = headerGeometry(io, path);
  itk::ImageIORegion region(3);
  for (unsigned a = 0; a < 3; ++a) region.SetSize(a, static_cast<itk::SizeValueType>(img.geometry.size[a]));
  io.SetIORegion(region);
  img.data.resize(img.geometry.voxelCount());
  try {
    io.Read(img.data.data());
  } catch (const itk::ExceptionObject& e) {
    throw InputError("cannot read image data of " + path.string() + " (truncated or corrupt?): " +
                     e.GetDescription());
  }
  return img;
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
  const auto io = inspect(path);
  if (isNifti(path) && niftiHasNonFinite(path))
    throw InputError(path.string() + ": image contains NaN or Inf values");
  ScalarImage img = io->GetComponentType() == IOComponent::FLOAT ? readNative<float>(*io, path) : readAs<float>(path);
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
  // Unsigned 8- and 16-bit files fit a Label as they are: no range check, no wide copy.
  if (ct == IOComponent::USHORT) return readNative<Label>(*io, path);
  if (ct == IOComponent::UCHAR) return readAs<Label>(path);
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
