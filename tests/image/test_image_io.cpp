#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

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
