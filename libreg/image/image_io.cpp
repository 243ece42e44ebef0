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
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/available_memory.h"
#include "core/input_file.h"
#include "image/gzip_check.h"
#include "image/itk_bridge.h"
#include "image/library_messages.h"

namespace brainshift {
namespace detail {

std::unique_lock<std::mutex> nrrdLock(const std::filesystem::path& path) {
  static std::mutex teem;
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".nrrd" || ext == ".nhdr" ? std::unique_lock<std::mutex>(teem) : std::unique_lock<std::mutex>();
}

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

// " (the image library says: TEXT)", or "" without text.
std::string inParentheses(const std::string& text) {
  return text.empty() ? "" : " (the image library says: " + text + ")";
}

// Opens the header and checks what every image input needs: exists, readable, 3-D, scalar,
// non-empty. Returns the IO object (its component type decides label/scalar handling).
// A header claiming more voxels than an int index reaches, or than fit in the memory still
// available (as 4-byte voxels, twice: ITK's buffer and ours), is refused before anything is
// allocated: otherwise the allocation fails deep inside ITK (std::bad_alloc, exit 1).
void refuseOversizedImage(const itk::ImageIOBase& io, const std::filesystem::path& path) {
  double voxels = 1;
  std::string dims;
  for (unsigned a = 0; a < 3; ++a) {
    const double n = static_cast<double>(io.GetDimensions(a));
    if (n > std::numeric_limits<int>::max())
      throw InputError(path.string() + ": the header claims " + std::to_string(io.GetDimensions(a)) +
                       " voxels along axis " + std::to_string(a) + ", more than 2^31 − 1");
    voxels *= n;
    dims += (a ? " x " : "") + std::to_string(io.GetDimensions(a));
  }
  const double need = 2 * 4 * voxels, available = availableMemoryBytes();
  if (voxels > std::numeric_limits<int>::max() || (std::isfinite(available) && need > available)) {
    std::ostringstream m;
    m.precision(3);
    m << path.string() << ": the header claims " << dims << " voxels (" << need / 1e9
      << " GB to read), more than " << (voxels > std::numeric_limits<int>::max() ? "an image here may hold (2^31 − 1 voxels)"
                                                                                   : "the memory available");
    if (std::isfinite(available)) m << " (" << available / 1e9 << " GB available)";
    throw InputError(m.str());
  }
}

bool isMetaImage(const std::filesystem::path& path);

// Refuses, before ITK reads it, a MetaImage header that MetaIO's parser (MET_Read) loops
// forever on (both found by tests/fuzz): a line without "Key = Value" ("NDims " alone), and an
// NDims that is not a small positive whole number (its arrays are read NDims values long).
void checkMetaImageHeader(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (int n = 1; n <= 1000 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos || line.find_first_not_of(" \t") == eq)
      throw InputError(path.string() + ": MetaImage header line " + std::to_string(n) + " is not 'Key = Value'");
    const std::size_t key = line.find_first_not_of(" \t");
    if (line.compare(key, 5, "NDims") == 0 && line.find_first_not_of(" \t", key + 5) == eq) {
      const std::string value = line.substr(eq + 1);
      char* end = nullptr;
      const long dims = std::strtol(value.c_str(), &end, 10);
      if (end == value.c_str() || value.find_first_not_of(" \t", std::size_t(end - value.c_str())) != std::string::npos ||
          dims < 1 || dims > 16)
        throw InputError(path.string() + ": MetaImage header line " + std::to_string(n) + ": NDims must be 1..16");
    }
    if (line.compare(key, 15, "ElementDataFile") == 0) return;  // the header's last line
  }
}

bool isNifti(const std::filesystem::path& path);
void checkNiftiGeometry(const std::filesystem::path& path);

itk::ImageIOBase::Pointer inspect(const std::filesystem::path& path) {
  detail::registerImageIO();
  requireInputFile(path, "image");
  if (isMetaImage(path)) checkMetaImageHeader(path);
  if (isNifti(path)) checkNiftiGeometry(path);
  const auto teem = detail::nrrdLock(path);
  LibraryMessages library;
  auto io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::CommonEnums::IOFileMode::ReadMode);
  if (!io)
    throw InputError("cannot read image (unknown format or corrupt header): " + path.string() +
                     inParentheses(library.take()));
  try {
    io->SetFileName(path.string());
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    throw InputError("cannot read image header of " + path.string() + ": " + detail::itkReason(e) +
                     inParentheses(library.take()));
  }
  library.take();
  if (io->GetNumberOfDimensions() != 3)
    throw InputError(path.string() + ": expected a 3-D image, found " +
                     std::to_string(io->GetNumberOfDimensions()) + "-D");
  if (io->GetNumberOfComponents() != 1)
    throw InputError(path.string() + ": expected a scalar image, found " +
                     std::to_string(io->GetNumberOfComponents()) + " components per voxel");
  for (unsigned a = 0; a < 3; ++a)
    if (io->GetDimensions(a) == 0) throw InputError(path.string() + ": image is empty (zero size)");
  refuseOversizedImage(*io, path);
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

// Where a single-file NIfTI-1/2 image keeps its voxels, from its header (zlib reads plain
// and gzipped files alike). `ok` is false for headers ITK reports itself.
struct NiftiLayout {
  bool ok = false;
  bool swap = false;       // header and voxels in the other byte order
  int datatype = 0;        // NIfTI datatype code
  int bytes = 0;           // per voxel
  long long count = 0;     // voxels
  long long offset = 0;    // vox_offset: where the voxels start
  bool header = false;     // a NIfTI-1/2 header was read (the fields below are its)
  bool finiteGeometry = true;  // pixdim, quatern_b/c/d, qoffset and srow all finite
};

NiftiLayout niftiLayout(gzFile f) {
  NiftiLayout L;
  unsigned char h[540];
  if (gzread(f, h, 4) != 4) return L;
  std::int32_t size;
  std::memcpy(&size, h, 4);
  L.swap = size != 348 && size != 540;
  if (L.swap) size = static_cast<std::int32_t>(__builtin_bswap32(static_cast<std::uint32_t>(size)));
  if (size != 348 && size != 540) return L;
  if (gzread(f, h + 4, static_cast<unsigned>(size - 4)) != size - 4) return L;
  auto get = [&](int at, auto v) {  // field of the header's type, byte order fixed
    std::memcpy(&v, h + at, sizeof v);
    if (L.swap) std::reverse(reinterpret_cast<unsigned char*>(&v), reinterpret_cast<unsigned char*>(&v) + sizeof v);
    return v;
  };
  const bool v1 = size == 348;
  // The geometry fields ITK turns into spacing, origin and direction (an SVD that aborts the
  // process on a NaN or Inf: tests/fuzz). NIfTI-1 floats: pixdim 76–107, quatern/qoffset
  // 256–279, srow 280–327; NIfTI-2 doubles: pixdim 104–167, quatern/qoffset 352–399,
  // srow 400–495.
  L.header = true;
  const auto finiteRange = [&](int from, int to, auto type) {
    for (int at = from; at < to; at += static_cast<int>(sizeof type))
      if (!std::isfinite(get(at, type))) return false;
    return true;
  };
  L.finiteGeometry = v1 ? finiteRange(76, 108, float{}) && finiteRange(256, 328, float{})
                        : finiteRange(104, 168, double{}) && finiteRange(352, 496, double{});
  L.datatype = get(v1 ? 70 : 12, std::int16_t{});
  // Bytes per voxel from the datatype, as niftilib takes it (bitpix, which may disagree, only
  // for a datatype it does not know; ITK refuses those).
  static const std::pair<int, int> sizes[] = {{2, 1}, {256, 1}, {4, 2}, {512, 2}, {8, 4}, {768, 4}, {16, 4},
                                              {2304, 4}, {128, 3}, {64, 8}, {1024, 8}, {1280, 8}, {32, 8},
                                              {1536, 16}, {1792, 16}, {2048, 32}};
  L.bytes = get(v1 ? 72 : 14, std::int16_t{}) / 8;  // bitpix
  for (const auto& [type, bytes] : sizes)
    if (type == L.datatype) L.bytes = bytes;
  const long long rank = v1 ? get(40, std::int16_t{}) : get(16, std::int64_t{});
  L.count = 1;
  for (long long a = 1; a <= std::min(rank, 7LL); ++a) {
    const long long n = v1 ? get(static_cast<int>(40 + 2 * a), std::int16_t{}) : get(static_cast<int>(16 + 8 * a), std::int64_t{});
    if (n <= 0 || L.count > (1LL << 50) / n) return L;  // empty or absurd: ITK refuses it
    L.count *= n;
  }
  if (v1) {  // vox_offset is a float in NIfTI-1: NaN or beyond 2^50 cannot be a file position
    const float offset = get(108, float{});
    if (!(offset < 0x1p50f)) return L;
    L.offset = offset > 0 ? static_cast<long long>(offset) : 0;
  } else {
    L.offset = get(168, std::int64_t{});
  }
  // An offset inside the header (negative, 0, NaN-free but too small) is read by niftilib from
  // the header's end: the voxels cannot start before it, so that is the least the file needs
  // (tests/fuzz: a negative vox_offset escaped the size check and ITK allocated 4.4 GB).
  L.offset = std::max<long long>(L.offset, size);
  L.ok = L.bytes > 0;
  return L;
}

// Refuses a NIfTI header whose spacing, quaternion, offset or sform holds a NaN or Inf
// before ITK reads it (ITK's orientation SVD aborts on them).
void checkNiftiGeometry(const std::filesystem::path& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return;  // ITK reports unreadable files
  const NiftiLayout L = niftiLayout(f);
  gzclose(f);
  if (L.header && !L.finiteGeometry)
    throw InputError(path.string() + ": the NIfTI header's geometry (pixdim, quatern, qoffset or srow) holds NaN or Inf");
}

// Refuses a single-file NIfTI whose voxel data is shorter than its header promises
// (vox_offset + voxels × bytes per voxel): ITK reads a cut file as half an image without
// an error. A gzipped file's stream is inflated whole first, which also checks its CRC-32
// and length trailer. Trailing bytes after the voxels are tolerated, as NIfTI readers do.
void checkNiftiSize(const std::filesystem::path& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) return;  // ITK reports unreadable files
  const NiftiLayout L = niftiLayout(f);
  const bool gzipped = gzdirect(f) == 0;
  gzclose(f);
  if (!L.ok) return;
  const std::uint64_t voxels = static_cast<std::uint64_t>(L.count) * static_cast<std::uint64_t>(L.bytes);
  const std::uint64_t need = static_cast<std::uint64_t>(L.offset) + voxels;
  const std::uint64_t have = gzipped ? verifiedGzipSize(path) : std::filesystem::file_size(path);
  if (have < need)
    throw InputError(path.string() + ": truncated image: the header promises " + std::to_string(voxels) +
                     " bytes of voxel data at offset " + std::to_string(L.offset) + " (" + std::to_string(need) +
                     " bytes in all), the file " + (gzipped ? "inflates to " : "has ") + std::to_string(have) +
                     " bytes");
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
  const NiftiLayout L = niftiLayout(f);
  if (!L.ok || (L.datatype != 16 && L.datatype != 64)) return false;  // only float32 / float64 can hold NaN
  const int bytes = L.datatype == 16 ? 4 : 8;
  const bool swap = L.swap;
  long long count = L.count;
  if (gzseek(f, static_cast<z_off_t>(L.offset), SEEK_SET) < 0) return false;
  std::vector<unsigned char> buf(1 << 20);
  while (count > 0) {
    const long long n = std::min<long long>(count, static_cast<long long>(buf.size()) / bytes);
    const int got = gzread(f, buf.data(), static_cast<unsigned>(n * bytes));
    if (got <= 0) return false;  // short file: checkNiftiSize reports it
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

// Bytes per element of a NRRD "type:" name; 0 for "block" and unknown names.
int nrrdTypeBytes(const std::string& t) {
  static const std::map<std::string, int> bytes = {
      {"signed char", 1}, {"int8", 1}, {"int8_t", 1}, {"uchar", 1}, {"unsigned char", 1}, {"uint8", 1},
      {"uint8_t", 1}, {"short", 2}, {"short int", 2}, {"signed short", 2}, {"signed short int", 2},
      {"int16", 2}, {"int16_t", 2}, {"ushort", 2}, {"unsigned short", 2}, {"unsigned short int", 2},
      {"uint16", 2}, {"uint16_t", 2}, {"int", 4}, {"signed int", 4}, {"int32", 4}, {"int32_t", 4},
      {"uint", 4}, {"unsigned int", 4}, {"uint32", 4}, {"uint32_t", 4}, {"longlong", 8}, {"long long", 8},
      {"long long int", 8}, {"signed long long", 8}, {"signed long long int", 8}, {"int64", 8}, {"int64_t", 8},
      {"ulonglong", 8}, {"unsigned long long", 8}, {"unsigned long long int", 8}, {"uint64", 8},
      {"uint64_t", 8}, {"float", 4}, {"double", 8}};
  const auto it = bytes.find(t);
  return it == bytes.end() ? 0 : it->second;
}

// Refuses a NRRD with "encoding: gzip" whose compressed data is damaged or does not hold
// exactly the elements its header promises (sizes × type size + byte skip): ITK's NRRD
// reader accepts a stream with flipped bytes or a failing CRC. The data, attached after the
// header or in one detached "data file:", is inflated whole (CRC-32 and length trailer
// checked). Layouts this check does not model (file lists, line skip) are left to ITK.
void checkNrrdGzip(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("NRRD", 0) != 0) return;  // ITK reports it
  std::map<std::string, std::string> field;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) break;
    if (line[0] == '#') continue;
    const auto colon = line.find(": ");
    if (colon == std::string::npos) continue;  // key:=value pairs
    std::string key = line.substr(0, colon);
    std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return std::tolower(c); });
    field[key] = line.substr(colon + 2);
  }
  const std::string enc = field["encoding"];
  if (enc != "gzip" && enc != "gz") return;
  const int elem = nrrdTypeBytes(field["type"]);
  if (elem == 0) return;
  std::istringstream sizes(field["sizes"]);
  std::uint64_t count = 1;
  long long n = 0;
  int axes = 0;
  while (sizes >> n) {
    if (n <= 0 || count > (1ULL << 50) / static_cast<std::uint64_t>(n)) return;  // ITK refuses it
    count *= static_cast<std::uint64_t>(n);
    ++axes;
  }
  if (axes == 0) return;
  long long byteSkip = 0, lineSkip = 0;
  try {
    if (field.count("byte skip")) byteSkip = std::stoll(field["byte skip"]);
    if (field.count("line skip")) lineSkip = std::stoll(field["line skip"]);
  } catch (const std::exception&) {
    return;  // ITK reports a malformed field
  }
  if (byteSkip < 0 || lineSkip != 0) return;
  std::filesystem::path data = path;
  std::uint64_t offset = 0;
  const std::string detached = field.count("data file") ? field["data file"] : field["datafile"];
  if (detached.empty()) {
    if (!in) return;  // header only, no data
    offset = static_cast<std::uint64_t>(in.tellg());
  } else {
    if (detached.find(' ') != std::string::npos || detached.find('%') != std::string::npos) return;  // lists
    data = std::filesystem::path(detached).is_absolute() ? std::filesystem::path(detached)
                                                         : path.parent_path() / detached;
    if (!std::filesystem::is_regular_file(data)) return;  // ITK reports it
  }
  const std::uint64_t need = count * static_cast<std::uint64_t>(elem) + static_cast<std::uint64_t>(byteSkip);
  const std::uint64_t have = verifiedGzipSize(data, offset);
  if (have != need)
    throw InputError(data.string() + ": the gzip data inflates to " + std::to_string(have) + " bytes, the header " +
                     (data == path ? std::string() : "(" + path.string() + ") ") + "promises " +
                     std::to_string(need) + " (" + std::to_string(count) + " elements of " + std::to_string(elem) +
                     " bytes" + (byteSkip ? " after a " + std::to_string(byteSkip) + "-byte skip" : "") + ")");
}

// Bytes per element of a MetaImage "ElementType"; 0 for unknown names.
int metaTypeBytes(const std::string& t) {
  static const std::map<std::string, int> bytes = {
      {"MET_CHAR", 1},  {"MET_UCHAR", 1}, {"MET_SHORT", 2},     {"MET_USHORT", 2},     {"MET_INT", 4},
      {"MET_UINT", 4},  {"MET_LONG", 4},  {"MET_ULONG", 4},     {"MET_LONG_LONG", 8},  {"MET_ULONG_LONG", 8},
      {"MET_FLOAT", 4}, {"MET_DOUBLE", 8}};
  const auto it = bytes.find(t);
  return it == bytes.end() ? 0 : it->second;
}

// Refuses a MetaImage (.mha/.mhd) with "CompressedData = True" whose zlib data is damaged
// or does not inflate to DimSize × channels × element size: ITK's MetaImage reader prints
// "Uncompress failed" and returns the image anyway. The data, after the header (LOCAL) or
// in one detached file, is inflated whole (Adler-32 checked). Lists and file patterns are
// left to ITK.
void checkMetaImageZlib(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::map<std::string, std::string> field;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto eq = line.find('=');
    if (eq == std::string::npos) return;  // not a MetaImage header: ITK reports it
    auto trim = [](std::string t) {
      const auto a = t.find_first_not_of(" \t"), b = t.find_last_not_of(" \t");
      return a == std::string::npos ? std::string() : t.substr(a, b - a + 1);
    };
    const std::string key = trim(line.substr(0, eq));
    field[key] = trim(line.substr(eq + 1));
    if (key == "ElementDataFile") break;  // the header's last field
  }
  if (!field.count("ElementDataFile")) return;
  std::string compressed = field["CompressedData"];
  std::transform(compressed.begin(), compressed.end(), compressed.begin(), [](unsigned char c) { return std::tolower(c); });
  if (compressed != "true") return;
  const int elem = metaTypeBytes(field["ElementType"]);
  if (elem == 0) return;
  std::uint64_t count = 1;
  long long n = 0;
  int axes = 0;
  std::istringstream dims(field["DimSize"] + " " + (field.count("ElementNumberOfChannels") ? field["ElementNumberOfChannels"] : "1"));
  while (dims >> n) {
    if (n <= 0 || count > (1ULL << 50) / static_cast<std::uint64_t>(n)) return;  // ITK refuses it
    count *= static_cast<std::uint64_t>(n);
    ++axes;
  }
  if (axes < 2) return;
  const std::string file = field["ElementDataFile"];
  std::filesystem::path data = path;
  std::uint64_t offset = 0;
  if (file == "LOCAL") {
    if (!in) return;
    offset = static_cast<std::uint64_t>(in.tellg());
  } else {
    if (file.find(' ') != std::string::npos || file.find('%') != std::string::npos || file.rfind("LIST", 0) == 0) return;
    data = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : path.parent_path() / file;
    if (!std::filesystem::is_regular_file(data)) return;  // ITK reports it
    if (field.count("HeaderSize") && field["HeaderSize"] != "0") return;
  }
  const std::uint64_t need = count * static_cast<std::uint64_t>(elem);
  const std::uint64_t have = verifiedZlibSize(data, offset);
  if (have != need)
    throw InputError(data.string() + ": the compressed data inflates to " + std::to_string(have) + " bytes, the header " +
                     (data == path ? std::string() : "(" + path.string() + ") ") + "promises " + std::to_string(need) +
                     " (" + std::to_string(count) + " elements of " + std::to_string(elem) + " bytes)");
}

bool isMetaImage(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".mha" || ext == ".mhd";
}

bool isNrrd(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".nrrd" || ext == ".nhdr";
}


template <class T>
Image<T> readAs(const std::filesystem::path& path) {
  using ItkImage = itk::Image<T, 3>;
  auto reader = itk::ImageFileReader<ItkImage>::New();
  reader->SetFileName(path.string());
  const auto teem = detail::nrrdLock(path);
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    throw InputError("cannot read image data of " + path.string() + " (truncated or corrupt?): " +
                     detail::itkReason(e));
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
  const auto teem = detail::nrrdLock(path);
  try {
    io.Read(img.data.data());
  } catch (const itk::ExceptionObject& e) {
    throw InputError("cannot read image data of " + path.string() + " (truncated or corrupt?): " +
                     detail::itkReason(e));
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
    const auto teem = detail::nrrdLock(path);
    try {
      writer->Update();
    } catch (const itk::ExceptionObject& e) {
      throw OutputError("cannot write image " + path.string() + ": " + detail::itkReason(e));
    }
  });
}

}  // namespace

// The voxel data is all there and intact, as far as the format lets us tell before ITK
// reads it (ITK reads short or damaged compressed data without an error).
void detail::checkPayload(const std::filesystem::path& path) {
  if (isNifti(path)) checkNiftiSize(path);
  if (isNrrd(path)) checkNrrdGzip(path);
  if (isMetaImage(path)) checkMetaImageZlib(path);
}

ImageGeometry readImageGeometry(const std::filesystem::path& path) {
  const auto io = inspect(path);
  return headerGeometry(*io, path);
}

ScalarImage readScalarImage(const std::filesystem::path& path) {
  const auto io = inspect(path);
  detail::checkPayload(path);
  if (isNifti(path) && niftiHasNonFinite(path))
    throw InputError(path.string() + ": image contains NaN or Inf values");
  ScalarImage img = io->GetComponentType() == IOComponent::FLOAT ? readNative<float>(*io, path) : readAs<float>(path);
  for (float v : img.data)
    if (!std::isfinite(v)) throw InputError(path.string() + ": image contains NaN or Inf values");
  return img;
}

LabelImage readLabelImage(const std::filesystem::path& path) {
  const auto io = inspect(path);
  detail::checkPayload(path);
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
