#include "warp/displacement_field_io.h"

#include <itkCompositeTransform.h>
#include <itkDisplacementFieldTransform.h>
#include <itkHDF5TransformIOFactory.h>
#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>
#include <itkMetaDataObject.h>
#include <itkTransformFactory.h>
#include <itkTransformFileReader.h>
#include <itk_hdf5.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <mutex>
#include <string>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/memory_file.h"
#include "image/itk_bridge.h"
#include "warp/h5_transform_image.h"
#include "warp/itk_field.h"

namespace brainshift {
namespace {

using FieldTransform = itk::DisplacementFieldTransform<double, 3>;

// Slicer's class for a displacement field stored in the modelling direction ("to parent"):
// ITK has none, and reads such a file only with this class registered. It stores and holds
// the field; it is never used to transform points.
class InverseFieldTransform : public FieldTransform {
 public:
  using Self = InverseFieldTransform;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);
  itkTypeMacro(InverseDisplacementFieldTransform, DisplacementFieldTransform);
};

// HDF5's automatic error stack printing is switched off: a bad .h5 is reported once, by our
// InputError naming the file, instead of after a page of HDF5-DIAG lines on stderr.
void registerTransformIO() {
  static std::once_flag once;
  std::call_once(once, [] {
    itk::HDF5TransformIOFactory::RegisterOneFactory();
    itk::TransformFactory<InverseFieldTransform>::RegisterTransform();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  });
}

void checkField(const DisplacementImage& field, const std::filesystem::path& path) {
  if (field.data.empty() || field.data.size() != field.geometry.voxelCount())
    throw OutputError("refusing to write an empty or inconsistent displacement field to " + path.string());
}

// writeAtomically, with filesystem errors (rename onto a directory, ...) as OutputError.
void writeFile(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write) {
  try {
    writeAtomically(path, write);
  } catch (const std::filesystem::filesystem_error& e) {
    throw OutputError("cannot write displacement field " + path.string() + ": " + e.what());
  }
}

std::string lowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

DisplacementImage readH5(const std::filesystem::path& path, FieldDirection& direction) {
  registerTransformIO();
  auto reader = itk::TransformFileReaderTemplate<double>::New();
  reader->SetFileName(path.string());
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    // ITK's message lists the IO classes it tried; its first line says what went wrong.
    const std::string what = detail::itkReason(e);
    const bool noIO = what.find("Could not create Transform IO object") != std::string::npos;
    throw InputError("cannot read transform file " + path.string() + ": " +
                     (noIO ? std::string("not a readable HDF5 transform file (truncated or corrupt?)")
                           : what.substr(0, what.find('\n'))));
  }
  const auto* list = reader->GetTransformList();
  if (list->empty()) throw InputError(path.string() + ": the transform file holds no transform");
  const itk::TransformBaseTemplate<double>* t = list->front().GetPointer();
  // Slicer and ANTs may wrap the field in a composite transform (ITK's reader then lists the
  // composite first, its parts after it); accept a composite of exactly one field.
  if (const auto* composite = dynamic_cast<const itk::CompositeTransform<double, 3>*>(t)) {
    if (composite->GetNumberOfTransforms() != 1)
      throw InputError(path.string() + ": expected one displacement field, found a composite of " +
                       std::to_string(composite->GetNumberOfTransforms()) + " transforms");
    t = composite->GetNthTransformConstPointer(0);
  } else if (list->size() != 1) {
    throw InputError(path.string() + ": expected one transform, found " + std::to_string(list->size()));
  }
  const auto* dft = dynamic_cast<const FieldTransform*>(t);
  direction = dynamic_cast<const InverseFieldTransform*>(t) ? FieldDirection::Modeling : FieldDirection::Resampling;
  if (!dft || !dft->GetDisplacementField())
    throw InputError(path.string() + ": not a 3-D DisplacementFieldTransform (found " +
                     std::string(t->GetNameOfClass()) + ")");
  return detail::fromItkField<double>(dft->GetDisplacementField());
}

DisplacementImage readImage(const std::filesystem::path& path, FieldDirection& direction) {
  detail::registerImageIO();
  auto header = detail::nrrdLock(path);
  auto io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::CommonEnums::IOFileMode::ReadMode);
  if (!io) throw InputError("cannot read displacement field (unknown format or corrupt header): " + path.string());
  try {
    io->SetFileName(path.string());
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    throw InputError("cannot read displacement field header of " + path.string() + ": " + detail::itkReason(e));
  }
  if (io->GetNumberOfDimensions() != 3 || io->GetNumberOfComponents() != 3)
    throw InputError(path.string() + ": expected a 3-D image with 3 components per voxel, found " +
                     std::to_string(io->GetNumberOfDimensions()) + "-D with " +
                     std::to_string(io->GetNumberOfComponents()) + " components");
  std::string type;
  itk::ExposeMetaData<std::string>(io->GetMetaDataDictionary(), "displacement field type", type);
  direction = type == "modeling" ? FieldDirection::Modeling : FieldDirection::Resampling;
  if (header.owns_lock()) header.unlock();
  auto reader = itk::ImageFileReader<detail::ItkVectorImage<float>>::New();
  reader->SetFileName(path.string());
  const auto teem = detail::nrrdLock(path);
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    throw InputError("cannot read displacement field data of " + path.string() + " (truncated or corrupt?): " +
                     detail::itkReason(e));
  }
  return detail::fromItkField<float>(reader->GetOutput());
}

}  // namespace

void writeDisplacementFieldH5(const DisplacementImage& field, const std::filesystem::path& path,
                              FieldDirection direction) {
  checkField(field, path);
  const std::string ext = lowerExtension(path);
  if (ext != ".h5" && ext != ".hdf5" && ext != ".hdf")
    throw OutputError("displacement field " + path.string() + ": expected a .h5 file name");
  registerTransformIO();  // HDF5's error printing off
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "the field's floats are contiguous");
  // ITK's DisplacementFieldTransform parameters, written without building one (a copy of
  // the field in doubles): fixed = size, origin, spacing, direction (row-major); parameters =
  // the field's components voxel by voxel, x fastest — the field's own float layout.
  const ImageGeometry& g = field.geometry;
  std::array<double, 18> fixed{};
  for (int a = 0; a < 3; ++a) {
    fixed[a] = g.size[a];
    fixed[3 + a] = g.origin[a];
    fixed[6 + a] = g.spacing[a];
    for (int b = 0; b < 3; ++b) fixed[9 + 3 * a + b] = g.direction(a, b);
  }
  const std::string type = std::string(direction == FieldDirection::Modeling ? "Inverse" : "") +
                           "DisplacementFieldTransform_float_3_3";
  const std::string bytes = itkTransformH5Image(type, fixed.data(), fixed.size(), field.data.front().data(),
                                                3 * field.data.size(), path.string());
  try {
    writeBytesAtomically(path, bytes);
  } catch (const std::filesystem::filesystem_error& e) {
    throw OutputError("cannot write displacement field " + path.string() + ": " + e.what());
  }
}

void writeDisplacementFieldNrrd(const DisplacementImage& field, const std::filesystem::path& path,
                                FieldDirection direction) {
  checkField(field, path);
  detail::registerImageIO();
  const std::string ext = lowerExtension(path);
  if (ext != ".nrrd" && ext != ".nhdr")
    throw OutputError("displacement field " + path.string() + ": expected a .nrrd file name");
  auto image = detail::toItkField<float>(field);
  // Slicer reads a vector NRRD with these keys as a grid transform, "resampling" as the
  // transform from parent, "modeling" as the transform to parent.
  auto& dict = image->GetMetaDataDictionary();
  itk::EncapsulateMetaData<std::string>(dict, "displacement field type",
                                        direction == FieldDirection::Modeling ? "modeling" : "resampling");
  itk::EncapsulateMetaData<std::string>(dict, "intent_code", "1006");
  writeFile(path, [&](const std::filesystem::path& tmp) {
    auto writer = itk::ImageFileWriter<detail::ItkVectorImage<float>>::New();
    writer->SetFileName(tmp.string());
    writer->SetInput(image);
    // Raw: zlib took 0.45 s for the default case's 39 MB modelling field, a quarter of the
    // whole registration; the .h5 beside it is as large.
    writer->SetUseCompression(false);
    const auto teem = detail::nrrdLock(path);
    try {
      writer->Update();
    } catch (const itk::ExceptionObject& e) {
      throw OutputError("cannot write displacement field " + path.string() + ": " + detail::itkReason(e));
    }
  });
}

DisplacementImage readDisplacementField(const std::filesystem::path& path, FieldDirection* direction) {
  if (!std::filesystem::is_regular_file(path)) throw InputError("displacement field file not found: " + path.string());
  const std::string ext = lowerExtension(path);
  FieldDirection dir = FieldDirection::Resampling;
  DisplacementImage field =
      (ext == ".h5" || ext == ".hdf5" || ext == ".hdf") ? readH5(path, dir) : readImage(path, dir);
  if (direction) *direction = dir;
  for (const auto& d : field.data)
    if (!d.allFinite()) throw InputError(path.string() + ": displacement field contains NaN or Inf values");
  return field;
}

}  // namespace brainshift
