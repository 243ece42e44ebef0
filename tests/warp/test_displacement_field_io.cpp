// Displacement-field files: ITK itself (TransformFileReader for .h5, a DisplacementFieldTransform
// over the read image for .nrrd) must map x to x + d(x); Slicer's NRRD keys; errors name the file.
#include <gtest/gtest.h>
#include <itkCompositeTransform.h>
#include <itkDisplacementFieldTransform.h>
#include <itkHDF5TransformIOFactory.h>
#include <itkImageFileReader.h>
#include <itkNrrdImageIOFactory.h>
#include <itkTransformFileReader.h>
#include <itkTransformFileWriter.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "image/image_io.h"
#include "warp/displacement_field_io.h"
#include "warp_test_util.h"

using namespace brainshift;
using brainshift::test::obliqueGrid;
using brainshift::test::voxelPoint;
namespace fs = std::filesystem;

namespace {

using ItkField = itk::Image<itk::Vector<double, 3>, 3>;
using ItkTransform = itk::DisplacementFieldTransform<double, 3>;

// d linear in the voxel index, so ITK's linear field interpolation is exact between voxels too.
Eigen::Vector3d fieldAt(const Eigen::Vector3d& ijk) {
  return Eigen::Vector3d(0.1 * ijk.x() - 0.3, -0.2 * ijk.y() + 0.05 * ijk.z(), 0.05 * ijk.z() + 1.0);
}

DisplacementImage testField() {
  DisplacementImage f;
  f.geometry = obliqueGrid({8, 7, 6}, Eigen::Vector3d(-30.5, 12.25, 4.0), Eigen::Vector3d(1.5, 1.25, 2.0),
                           Eigen::Vector3d(1, 1, 0), 30.0);
  const auto& g = f.geometry;
  f.data.resize(g.voxelCount());
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) f.data[g.linear(i, j, k)] = fieldAt(Eigen::Vector3d(i, j, k)).cast<float>();
  return f;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("brainshift_warp_io_" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

// Checks that `transform` maps voxel centres and cell midpoints x to x + d(x).
void expectTransformsLikeField(const ItkTransform* transform, const ImageGeometry& g) {
  double maxErr = 0;
  for (int k = 0; k + 1 < g.size[2]; ++k)
    for (int j = 0; j + 1 < g.size[1]; ++j)
      for (int i = 0; i + 1 < g.size[0]; ++i)
        for (double off : {0.0, 0.5}) {
          const Eigen::Vector3d ijk(i + off, j + off, k + off);
          const Eigen::Vector3d x = g.indexToPhysical(ijk);
          ItkTransform::InputPointType p;
          for (int a = 0; a < 3; ++a) p[a] = x[a];
          const auto y = transform->TransformPoint(p);
          const Eigen::Vector3d expected = x + fieldAt(ijk);
          for (int a = 0; a < 3; ++a) maxErr = std::max(maxErr, std::abs(y[a] - expected[a]));
        }
  EXPECT_LT(maxErr, 1e-5);
}

std::string nrrdHeader(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string header, line;
  while (std::getline(in, line) && !line.empty()) header += line + "\n";
  return header;
}

void expectSameField(const DisplacementImage& a, const DisplacementImage& b) {
  EXPECT_EQ(a.geometry.size, b.geometry.size);
  EXPECT_LT((a.geometry.origin - b.geometry.origin).norm(), 1e-9);
  EXPECT_LT((a.geometry.spacing - b.geometry.spacing).norm(), 1e-9);
  EXPECT_LT((a.geometry.direction - b.geometry.direction).norm(), 1e-9);
  ASSERT_EQ(a.data.size(), b.data.size());
  for (std::size_t v = 0; v < a.data.size(); ++v) ASSERT_LT((a.data[v] - b.data[v]).norm(), 1e-6f);
}

bool hasPartialFiles(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(".partial-", 0) == 0) return true;
  return false;
}

}  // namespace

TEST(DisplacementFieldIO, H5IsAnItkDisplacementFieldTransform) {
  TempDir dir;
  const DisplacementImage f = testField();
  const fs::path path = dir.path / "field.h5";
  writeDisplacementFieldH5(f, path);
  itk::HDF5TransformIOFactory::RegisterOneFactory();
  auto reader = itk::TransformFileReaderTemplate<double>::New();
  reader->SetFileName(path.string());
  reader->Update();
  ASSERT_EQ(reader->GetTransformList()->size(), 1u);
  const auto* t = dynamic_cast<const ItkTransform*>(reader->GetTransformList()->front().GetPointer());
  ASSERT_NE(t, nullptr) << reader->GetTransformList()->front()->GetNameOfClass();
  expectTransformsLikeField(t, f.geometry);
  expectSameField(readDisplacementField(path), f);
  EXPECT_FALSE(hasPartialFiles(dir.path));
}

// The modelling direction: Slicer's InverseDisplacementFieldTransform in .h5, `displacement
// field type:=modeling` in .nrrd; both read back as Modeling with the same field, and the
// resampling files as Resampling.
TEST(DisplacementFieldIO, ModelingFieldsSayTheirDirection) {
  TempDir dir;
  const DisplacementImage f = testField();
  for (const char* name : {"model.h5", "model.nrrd", "resample.h5", "resample.nrrd"}) {
    const bool modeling = std::string(name).rfind("model", 0) == 0;
    const fs::path path = dir.path / name;
    const FieldDirection written = modeling ? FieldDirection::Modeling : FieldDirection::Resampling;
    if (path.extension() == ".h5") writeDisplacementFieldH5(f, path, written);
    else writeDisplacementFieldNrrd(f, path, written);
    FieldDirection read = modeling ? FieldDirection::Resampling : FieldDirection::Modeling;
    expectSameField(readDisplacementField(path, &read), f);
    EXPECT_EQ(read, written) << name;
  }
  std::ifstream h5(dir.path / "model.h5", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(h5)), {});
  EXPECT_NE(bytes.find("InverseDisplacementFieldTransform_float_3_3"), std::string::npos);
  EXPECT_NE(nrrdHeader(dir.path / "model.nrrd").find("displacement field type:=modeling\n"), std::string::npos);
}

TEST(DisplacementFieldIO, ReadsAFieldInsideACompositeTransform) {
  TempDir dir;
  const DisplacementImage f = testField();
  const fs::path single = dir.path / "single.h5", composite = dir.path / "composite.h5";
  writeDisplacementFieldH5(f, single);
  itk::HDF5TransformIOFactory::RegisterOneFactory();
  auto reader = itk::TransformFileReaderTemplate<double>::New();
  reader->SetFileName(single.string());
  reader->Update();
  auto comp = itk::CompositeTransform<double, 3>::New();
  comp->AddTransform(dynamic_cast<ItkTransform*>(reader->GetTransformList()->front().GetPointer()));
  auto writer = itk::TransformFileWriterTemplate<double>::New();
  writer->SetInput(comp);
  writer->SetFileName(composite.string());
  writer->Update();
  expectSameField(readDisplacementField(composite), f);
}

TEST(DisplacementFieldIO, NrrdHasSlicerKeysAndTransformsLikeTheField) {
  TempDir dir;
  const DisplacementImage f = testField();
  const fs::path path = dir.path / "field.nrrd";
  writeDisplacementFieldNrrd(f, path);
  const std::string header = nrrdHeader(path);
  EXPECT_NE(header.find("displacement field type:=resampling\n"), std::string::npos) << header;
  EXPECT_NE(header.find("intent_code:=1006\n"), std::string::npos) << header;
  EXPECT_NE(header.find("space: left-posterior-superior"), std::string::npos) << header;
  EXPECT_NE(header.find("sizes: 3 8 7 6"), std::string::npos) << header;
  EXPECT_NE(header.find("kinds: vector domain domain domain"), std::string::npos) << header;

  itk::NrrdImageIOFactory::RegisterOneFactory();
  auto reader = itk::ImageFileReader<ItkField>::New();
  reader->SetFileName(path.string());
  reader->Update();
  auto t = ItkTransform::New();
  t->SetDisplacementField(reader->GetOutput());
  expectTransformsLikeField(t, f.geometry);
  expectSameField(readDisplacementField(path), f);
  EXPECT_FALSE(hasPartialFiles(dir.path));
}

TEST(DisplacementFieldIO, BadPathsNameTheFile) {
  TempDir dir;
  const DisplacementImage f = testField();
  const auto expectMessage = [](auto&& call, const std::string& name) {
    try {
      call();
      ADD_FAILURE() << "no exception for " << name;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  const fs::path missing = dir.path / "missing.h5";
  EXPECT_THROW(readDisplacementField(missing), InputError);
  expectMessage([&] { readDisplacementField(missing); }, missing.string());

  const fs::path garbage = dir.path / "garbage.h5";
  std::ofstream(garbage) << "not an hdf5 file";
  EXPECT_THROW(readDisplacementField(garbage), InputError);
  expectMessage([&] { readDisplacementField(garbage); }, garbage.string());

  const fs::path garbageNrrd = dir.path / "garbage.nrrd";
  std::ofstream(garbageNrrd) << "NRRD0004\nthis is not a header\n";
  EXPECT_THROW(readDisplacementField(garbageNrrd), InputError);

  // A scalar image is not a displacement field.
  ScalarImage scalar;
  scalar.geometry = f.geometry;
  scalar.data.assign(f.geometry.voxelCount(), 1.0f);
  const fs::path scalarPath = dir.path / "scalar.nrrd";
  writeScalarImage(scalar, scalarPath);
  EXPECT_THROW(readDisplacementField(scalarPath), InputError);
  expectMessage([&] { readDisplacementField(scalarPath); }, scalarPath.string());

  const fs::path noDir = dir.path / "no_such_dir" / "field.h5";
  EXPECT_THROW(writeDisplacementFieldH5(f, noDir), OutputError);
  expectMessage([&] { writeDisplacementFieldH5(f, noDir); }, noDir.string());
  const fs::path noDirNrrd = dir.path / "no_such_dir" / "field.nrrd";
  EXPECT_THROW(writeDisplacementFieldNrrd(f, noDirNrrd), OutputError);
  const fs::path wrongExt = dir.path / "field.txt";
  EXPECT_THROW(writeDisplacementFieldH5(f, wrongExt), OutputError);
  EXPECT_THROW(writeDisplacementFieldNrrd(f, wrongExt), OutputError);
  EXPECT_FALSE(fs::exists(wrongExt));
  EXPECT_FALSE(hasPartialFiles(dir.path));
}

// A truncated .h5 is one clear InputError naming the file, with none of HDF5's own
// diagnostics on stderr before it.
TEST(DisplacementFieldIO, TruncatedH5IsOneMessageWithoutHdf5Diagnostics) {
  const fs::path dir = fs::temp_directory_path() / "brainshift_test_truncated_h5";
  fs::create_directories(dir);
  writeDisplacementFieldH5(testField(), dir / "field.h5");
  fs::resize_file(dir / "field.h5", fs::file_size(dir / "field.h5") / 2);
  testing::internal::CaptureStderr();
  try {
    readDisplacementField(dir / "field.h5");
    ADD_FAILURE() << "truncated .h5 accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((dir / "field.h5").string()), std::string::npos) << m;
    EXPECT_NE(m.find("not a readable HDF5 transform file"), std::string::npos) << m;
  }
  const std::string printed = testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed.find("HDF5-DIAG"), std::string::npos) << printed;
  fs::remove_all(dir);
}
