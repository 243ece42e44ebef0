// libFuzzer harness: NRRD (attached data, raw or gzip), NIfTI (.nii, .nii.gz) and MetaImage
// (.mha) headers and data through readImageGeometry, readScalarImage and readLabelImage, and
// NRRD files through readSegmentation (Slicer .seg.nrrd, layered or not).
// The format is chosen from the bytes as a user's file extension would name it.
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "fuzz_input.h"
#include "image/image_io.h"
#include "image/segmentation_io.h"

namespace {

std::string extensionFor(const uint8_t* data, size_t size) {
  using brainshift::fuzz::startsWith;
  if (startsWith(data, size, "NRRD")) return ".nrrd";
  if (startsWith(data, size, "ObjectType") || startsWith(data, size, "NDims")) return ".mha";
  if (startsWith(data, size, "\x1f\x8b")) return ".nii.gz";
  return ".nii";
}

template <class Image>
void checkImage(const Image& image) {
  using brainshift::fuzz::finding;
  const auto& g = image.geometry;
  const long long n = 1LL * g.size[0] * g.size[1] * g.size[2];
  if (n <= 0 || static_cast<long long>(image.data.size()) != n) finding("voxel count differs from the size");
  if constexpr (std::is_floating_point_v<typename decltype(image.data)::value_type>)
    for (const auto v : image.data)
      if (!std::isfinite(v)) finding("non-finite voxel accepted");
  for (int a = 0; a < 3; ++a)
    if (!(g.spacing[a] > 0) || !std::isfinite(g.spacing[a]) || !std::isfinite(g.origin[a]))
      finding("non-positive or non-finite spacing/origin accepted");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace brainshift;
  const fuzz::InputFile file(data, size, extensionFor(data, size));
  const std::string name = file.path().string();
  fuzz::expectReadOrInputError([&] { (void)readImageGeometry(file.path()); }, name);
  fuzz::expectReadOrInputError([&] { checkImage(readScalarImage(file.path())); }, name);
  fuzz::expectReadOrInputError([&] { checkImage(readLabelImage(file.path())); }, name);
  if (file.path().extension() == ".nrrd")  // Slicer segmentations, layered or not
    fuzz::expectReadOrInputError(
        [&] {
          const Segmentation s = readSegmentation(file.path(), [](const std::string& n) { return int(n.size() % 3); });
          checkImage(s.labels);
          for (Label v : s.labels.data)
            if (v != 0 && s.layers > 1 && !s.names.count(v)) fuzz::finding("flattened voxel of no segment");
        },
        name);
  return 0;
}
