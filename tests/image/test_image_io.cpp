#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <limits>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/error.h"
#include "image/image_io.h"
#include "image/labelmap.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {

// A directory per test: CTest runs tests in parallel processes.
fs::path scratch(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string dir = std::string("brainshift_test_image_") + info->test_suite_name() + "_" + info->name();
  for (char& c : dir)
    if (c == '/') c = '_';
  const fs::path d = fs::temp_directory_path() / dir;
  fs::create_directories(d);
  return d / name;
}

// A small image with deliberately awkward geometry: anisotropic spacing, off-centre origin,
// an oblique right-handed direction.
ImageGeometry obliqueGeometry() {
  ImageGeometry g;
  g.size = {7, 5, 4};
  g.spacing = {0.9, 1.3, 2.5};
  g.origin = {-101.5, 12.25, 33.0};
  g.direction = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return g;
}

template <class T>
Image<T> ramp(const ImageGeometry& g) {
  Image<T> img{g, {}};
  img.data.resize(g.voxelCount());
  for (std::size_t v = 0; v < img.data.size(); ++v) img.data[v] = static_cast<T>(v % 251);
  return img;
}

void expectSameGeometry(const ImageGeometry& a, const ImageGeometry& b, double tol) {
  EXPECT_EQ(a.size, b.size);
  EXPECT_TRUE(a.origin.isApprox(b.origin, tol)) << a.origin.transpose() << " vs " << b.origin.transpose();
  EXPECT_TRUE(a.spacing.isApprox(b.spacing, tol));
  EXPECT_LT((a.direction - b.direction).cwiseAbs().maxCoeff(), tol);
}

}  // namespace

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, ScalarAndLabelImagesKeepGeometryAndValues) {
  const ImageGeometry g = obliqueGeometry();
  const auto t1 = ramp<float>(g);
  const auto lab = ramp<Label>(g);
  const fs::path pt = scratch("t1" + GetParam()), pl = scratch("labels" + GetParam());
  writeScalarImage(t1, pt);
  writeLabelImage(lab, pl);
  const ScalarImage t1r = readScalarImage(pt);
  const LabelImage labr = readLabelImage(pl);
  // NIfTI stores geometry in single precision (qform/sform): allow 1e-5 there.
  const double tol = GetParam().find(".nii") != std::string::npos ? 1e-5 : 1e-12;
  expectSameGeometry(t1r.geometry, g, tol);
  expectSameGeometry(labr.geometry, g, tol);
  EXPECT_EQ(t1r.data, t1.data);
  EXPECT_EQ(labr.data, lab.data);
  // No temporary left next to the outputs.
  for (const auto& e : fs::directory_iterator(pt.parent_path()))
    EXPECT_EQ(e.path().filename().string().rfind(".partial-", 0), std::string::npos) << e.path();
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values(".nrrd", ".nii.gz", ".mha"));

// A detached NRRD (.nhdr + data file): the header names its data file by its final name, and
// that file is there; nothing temporary is left.
TEST(ImageOutput, DetachedNrrdHeaderNamesItsDataFileAsWritten) {
  const fs::path dir = fs::temp_directory_path() / "brainshift_test_nhdr";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const ImageGeometry g = obliqueGeometry();
  const auto lab = ramp<Label>(g);
  writeLabelImage(lab, dir / "labels.nhdr");
  std::ifstream in(dir / "labels.nhdr");
  std::string line, dataFile;
  while (std::getline(in, line))
    if (line.rfind("data file: ", 0) == 0) dataFile = line.substr(11);
  ASSERT_FALSE(dataFile.empty());
  EXPECT_EQ(dataFile.find(".partial"), std::string::npos) << dataFile;
  EXPECT_TRUE(fs::exists(dir / dataFile)) << dataFile;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().rfind(".partial-", 0), std::string::npos) << e.path();
  EXPECT_EQ(readLabelImage(dir / "labels.nhdr").data, lab.data);
}

TEST(ImageGeometry, IndexPhysicalRoundTrip) {
  const ImageGeometry g = obliqueGeometry();
  const Eigen::Vector3d ijk(2.5, -1.0, 3.25);
  EXPECT_TRUE(g.physicalToIndex(g.indexToPhysical(ijk)).isApprox(ijk, 1e-12));
  EXPECT_TRUE(g.indexToPhysical(Eigen::Vector3d::Zero()).isApprox(g.origin));
}

TEST(ImageInput, MissingFileIsAnInputErrorNamingTheFile) {
  try {
    readLabelImage("/nonexistent/dir/labels.nrrd");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/labels.nrrd"), std::string::npos);
  }
}

TEST(ImageInput, CorruptFilesAreInputErrors) {
  const fs::path garbage = scratch("garbage.nrrd");
  std::ofstream(garbage) << "this is not an image\n";
  EXPECT_THROW(readScalarImage(garbage), InputError);
  // A valid header whose data is truncated.
  const fs::path truncated = scratch("truncated.nrrd");
  std::ofstream(truncated) << "NRRD0004\ntype: float\ndimension: 3\nsizes: 10 10 10\n"
                              "encoding: raw\nendian: little\n\n0123";
  EXPECT_THROW(readScalarImage(truncated), InputError);
}

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// The InputError `read` throws, which must name the file and contain `what`.
template <class Read>
void expectInputError(Read read, const fs::path& file, const std::string& what) {
  try {
    read();
    FAIL() << "expected an InputError for " << file;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

// Labels that do not compress: a compressed file much larger than zlib's read buffers, so
// that ITK's header read does not reach (and check) the end of the gzip stream.
LabelImage noise() {
  ImageGeometry g;
  g.size = {64, 64, 32};
  LabelImage img{g, {}};
  img.data.resize(g.voxelCount());
  std::uint32_t x = 12345;
  for (Label& v : img.data) v = static_cast<Label>((x = x * 1664525u + 1013904223u) >> 16);
  return img;
}

}  // namespace

TEST(ImageInput, NiftiCutMidDataIsRefusedWithExpectedAndFoundSizes) {
  const ImageGeometry g = obliqueGeometry();  // 140 voxels
  const fs::path lab = scratch("labels.nii"), t1 = scratch("t1.nii");
  writeLabelImage(ramp<Label>(g), lab);
  writeScalarImage(ramp<float>(g), t1);
  const auto full = fs::file_size(lab);
  fs::resize_file(lab, full - 100);
  fs::resize_file(t1, fs::file_size(t1) - 1);
  expectInputError([&] { readLabelImage(lab); }, lab, "the file has " + std::to_string(full - 100) + " bytes");
  expectInputError([&] { readScalarImage(t1); }, t1, "truncated");
}

// The voxel size comes from the datatype, as niftilib takes it: a header whose bitpix says 0
// must not escape the size check (tests/fuzz found one that read 4.6 M voxels from 483 bytes).
TEST(ImageInput, NiftiWithZeroBitpixIsStillCheckedAgainstTheFileSize) {
  const fs::path lab = scratch("labels.nii");
  writeLabelImage(ramp<Label>(obliqueGeometry()), lab);
  std::string bytes = slurp(lab);
  bytes[72] = bytes[73] = 0;  // bitpix
  bytes.resize(bytes.size() - 10);
  spit(lab, bytes);
  expectInputError([&] { readLabelImage(lab); }, lab, "truncated");
  // Nor one whose vox_offset lies inside the header (a negative float here): the voxels start
  // at the header's end at the earliest.
  const float negative = -1e-10f;
  std::memcpy(&bytes[108], &negative, 4);
  spit(lab, bytes);
  expectInputError([&] { readLabelImage(lab); }, lab, "truncated");
}

// A NaN or Inf in the header's geometry (spacing, quaternion, offset, sform) is refused before
// ITK reads it: ITK's orientation SVD aborted the process on one (tests/fuzz).
TEST(ImageInput, NiftiWithNonFiniteGeometryIsRefusedBeforeItk) {
  const fs::path lab = scratch("labels.nii");
  writeLabelImage(ramp<Label>(obliqueGeometry()), lab);
  const std::string good = slurp(lab);
  for (int at : {80, 256, 276, 300, 324}) {  // pixdim[1], quatern_b, qoffset_z, srow_y[1], srow_z[3]
    std::string bytes = good;
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
      std::memcpy(&bytes[at], &bad, 4);
      spit(lab, bytes);
      expectInputError([&] { readImageGeometry(lab); }, lab, "holds NaN or Inf");
      expectInputError([&] { readLabelImage(lab); }, lab, "holds NaN or Inf");
    }
  }
  spit(lab, good);
  EXPECT_NO_THROW(readLabelImage(lab));
}

// The NIfTI library under ITK prints "** ERROR ..." lines for a header it refuses; the user
// sees one message naming the file, with the library's reason inside it, and nothing before.
TEST(ImageInput, BadNiftiHeaderIsOneMessageWithoutTheLibrarysOwnLines) {
  const fs::path lab = scratch("labels.nii");
  writeLabelImage(ramp<Label>(obliqueGeometry()), lab);
  std::string bytes = slurp(lab);
  bytes[70] = 0x7f;  // datatype (int16 at byte 70): no NIfTI type
  bytes[71] = 0x00;
  spit(lab, bytes);
  ::testing::internal::CaptureStderr();
  expectInputError([&] { readLabelImage(lab); }, lab, "bad datatype");
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed.find("** ERROR"), std::string::npos) << printed;
}

TEST(ImageInput, TruncatedOrCorruptNiftiGzIsRefused) {
  const LabelImage labels = noise();
  const fs::path good = scratch("labels.nii.gz");
  writeLabelImage(labels, good);
  const std::string bytes = slurp(good);
  ASSERT_GT(bytes.size(), 200000u);
  const fs::path cut = scratch("cut.nii.gz"), crc = scratch("crc.nii.gz"), flipped = scratch("flipped.nii.gz");
  spit(cut, bytes.substr(0, bytes.size() / 2));
  std::string b = bytes;
  b[b.size() - 8] ^= 0x5a;  // first byte of the CRC-32 trailer
  spit(crc, b);
  b = bytes;
  b[b.size() / 2] ^= 0xff;  // inside the deflate data
  spit(flipped, b);
  expectInputError([&] { readLabelImage(cut); }, cut, "truncated");
  expectInputError([&] { readLabelImage(crc); }, crc, "corrupt gzip data");
  expectInputError([&] { readLabelImage(flipped); }, flipped, "gzip");
  expectInputError([&] { readScalarImage(crc); }, crc, "corrupt gzip data");
  EXPECT_EQ(readLabelImage(good).data, labels.data);
}

TEST(ImageInput, GzipNrrdWithFlippedOrMissingBytesIsRefused) {
  const LabelImage labels = noise();
  const fs::path good = scratch("labels.nrrd");
  writeLabelImage(labels, good);
  const std::string bytes = slurp(good);
  ASSERT_NE(bytes.find("encoding: gzip"), std::string::npos);
  const std::size_t data = bytes.find("\n\n") + 2;
  ASSERT_LT(data + 20, bytes.size());
  const fs::path flipped = scratch("flipped.nrrd"), crc = scratch("crc.nrrd"), cut = scratch("cut.nrrd");
  std::string b = bytes;
  b[data + (bytes.size() - data) / 2] ^= 0xff;
  spit(flipped, b);
  b = bytes;
  b[b.size() - 6] ^= 0x01;  // inside the CRC-32 trailer
  spit(crc, b);
  spit(cut, bytes.substr(0, data + (bytes.size() - data) / 2));
  expectInputError([&] { readLabelImage(flipped); }, flipped, "gzip");
  expectInputError([&] { readLabelImage(crc); }, crc, "corrupt gzip data");
  expectInputError([&] { readScalarImage(cut); }, cut, "truncated");
  // Intact data that holds fewer elements than the header's sizes promise.
  const fs::path lying = scratch("lying.nrrd");
  std::string h = bytes;
  const auto at = h.find("sizes: 64 64 32");
  ASSERT_NE(at, std::string::npos);
  h.replace(at, 15, "sizes: 64 64 33");
  spit(lying, h);
  expectInputError([&] { readLabelImage(lying); }, lying, "promises 270336");
  EXPECT_EQ(readLabelImage(good).data, labels.data);
}

// MetaIO's header parser loops forever on these (tests/fuzz): refused before ITK reads them.
TEST(ImageInput, MetaImageHeadersThatHangMetaIOAreRefused) {
  const LabelImage labels = noise();
  const fs::path good = scratch("labels.mha"), bare = scratch("bare.mha"), negative = scratch("negative.mha");
  writeLabelImage(labels, good);
  const std::string bytes = slurp(good);
  const auto at = bytes.find("NDims = 3");
  ASSERT_NE(at, std::string::npos);
  std::string b = bytes;
  spit(bare, b.replace(at, 9, "NDims    "));
  b = bytes;
  spit(negative, b.replace(at, 9, "NDims =-3"));
  expectInputError([&] { readImageGeometry(bare); }, bare, "is not 'Key = Value'");
  expectInputError([&] { readImageGeometry(negative); }, negative, "NDims must be 1..16");
  EXPECT_EQ(readLabelImage(good).data, labels.data);
}

TEST(ImageInput, CompressedMetaImageWithFlippedOrMissingBytesIsRefused) {
  const LabelImage labels = noise();
  const fs::path good = scratch("labels.mha");
  writeLabelImage(labels, good);
  EXPECT_EQ(readLabelImage(good).data, labels.data);
  const std::string bytes = slurp(good);
  ASSERT_NE(bytes.find("CompressedData = True"), std::string::npos);
  const std::size_t data = bytes.find('\n', bytes.find("ElementDataFile = LOCAL")) + 1;
  ASSERT_LT(data + 1000, bytes.size());
  const fs::path flipped = scratch("flipped.mha"), adler = scratch("adler.mha"), cut = scratch("cut.mha");
  std::string b = bytes;
  b[data + (bytes.size() - data) / 2] ^= 0xff;
  spit(flipped, b);
  b = bytes;
  b[b.size() - 2] ^= 0x01;  // inside the Adler-32 trailer
  spit(adler, b);
  spit(cut, bytes.substr(0, data + (bytes.size() - data) / 2));
  expectInputError([&] { readLabelImage(flipped); }, flipped, "zlib");
  expectInputError([&] { readLabelImage(adler); }, adler, "Adler-32 mismatch");
  expectInputError([&] { readScalarImage(cut); }, cut, "truncated");
}

TEST(ImageInput, DetachedGzipNrrdDataWithFlippedBytesIsRefusedNamingTheDataFile) {
  const LabelImage labels = noise();
  const fs::path header = scratch("labels.nhdr");
  writeLabelImage(labels, header);
  EXPECT_EQ(readLabelImage(header).data, labels.data);
  const std::string h = slurp(header);
  const auto at = h.find("data file: ");
  ASSERT_NE(at, std::string::npos) << h;
  const fs::path data = header.parent_path() / h.substr(at + 11, h.find('\n', at) - at - 11);
  std::string b = slurp(data);
  ASSERT_GT(b.size(), 1000u);
  b[b.size() / 2] ^= 0xff;
  spit(data, b);
  expectInputError([&] { readLabelImage(header); }, data, "gzip");
}

TEST(ImageInput, FloatLabelmapIsRefusedWithThePixelType) {
  const fs::path p = scratch("float_labels.nrrd");
  writeScalarImage(ramp<float>(obliqueGeometry()), p);
  try {
    readLabelImage(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pixel type"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("float_labels.nrrd"), std::string::npos);
  }
}

TEST(ImageInput, TwoDimensionalAndEmptyImagesAreRefused) {
  const fs::path flat = scratch("flat.nrrd");
  std::ofstream(flat) << "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 2 2\nencoding: ascii\n\n1 2 3 4\n";
  EXPECT_THROW(readLabelImage(flat), InputError);
  const fs::path empty = scratch("empty.nrrd");
  std::ofstream(empty) << "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 0 2 2\nencoding: ascii\n\n";
  EXPECT_THROW(readLabelImage(empty), InputError);
}

TEST(ImageInput, NaNInScalarImageIsRefused) {
  auto img = ramp<float>(obliqueGeometry());
  img.data[3] = std::numeric_limits<float>::quiet_NaN();
  const fs::path p = scratch("nan.nrrd");
  writeScalarImage(img, p);
  EXPECT_THROW(readScalarImage(p), InputError);
}

TEST(Labelmap, CountsAndRequiredLabels) {
  auto lab = ramp<Label>(obliqueGeometry());  // values 0..139 (140 voxels)
  const auto counts = labelVoxelCounts(lab);
  EXPECT_EQ(counts.size(), lab.data.size());
  EXPECT_NO_THROW(requireLabels(lab, {1, 2, 139}, "--labels x.nrrd"));
  try {
    requireLabels(lab, {1, 200}, "--labels x.nrrd");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("200"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("x.nrrd"), std::string::npos);
  }
}

TEST(ImageOutput, MissingOutputDirectoryIsAnOutputError) {
  EXPECT_THROW(writeLabelImage(ramp<Label>(obliqueGeometry()), "/nonexistent/out.nrrd"), OutputError);
}

// Headers that claim more voxels than can be held are refused before any allocation (they
// used to end in std::bad_alloc inside ITK, exit 1), naming the file and the sizes.
TEST(ImageInput, HeaderClaimingAHugeImageIsRefusedBeforeAllocating) {
  const fs::path dir = fs::temp_directory_path() / "brainshift_test_huge_header";
  fs::create_directories(dir);
  for (const std::string sizes : {"100000 100000 100000", "32767 32767 32767"}) {
    const fs::path p = dir / "huge.nrrd";
    std::ofstream(p) << "NRRD0004\ntype: short\ndimension: 3\nsizes: " << sizes
                     << "\nencoding: raw\nendian: little\nspace: left-posterior-superior\n"
                        "space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (0,0,0)\n\n";
    try {
      readLabelImage(p);
      FAIL() << "accepted " << sizes;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(p.string()), std::string::npos) << m;
      EXPECT_NE(m.find("the header claims"), std::string::npos) << m;
    }
    EXPECT_THROW(readScalarImage(p), InputError);
  }
  fs::remove_all(dir);
}

// /dev/null exists but is no image: said so, not "file not found".
TEST(ImageInput, DeviceIsNotAnImageFile) {
  try {
    readLabelImage("/dev/null");
    FAIL() << "/dev/null accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}
