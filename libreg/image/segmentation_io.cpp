#include "image/segmentation_io.h"

#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>
#include <itkVectorImage.h>
#include <itkMetaDataObject.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "core/atomic_write.h"
#include "core/available_memory.h"
#include "core/error.h"
#include "core/input_file.h"
#include "image/image_io.h"
#include "image/itk_bridge.h"
#include "image/library_messages.h"

namespace brainshift {

namespace {

// One segment's keys: SegmentN_Name, _LabelValue, _Layer (0 when absent).
struct SegmentKey {
  std::string name;
  Label value = 0;
  int layer = 0;
};

std::vector<SegmentKey> segmentKeys(const itk::MetaDataDictionary& dict, const std::filesystem::path& path) {
  auto get = [&](const std::string& key, std::string& value) { return itk::ExposeMetaData<std::string>(dict, key, value); };
  auto number = [&](const std::string& key, const std::string& text, long lo, long hi) {
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || v < lo || v > hi)
      throw InputError(path.string() + ": " + key + " '" + text + "' is not an integer " + std::to_string(lo) + ".." +
                       std::to_string(hi));
    return v;
  };
  std::vector<SegmentKey> keys;
  for (int n = 0;; ++n) {
    const std::string p = "Segment" + std::to_string(n) + "_";
    SegmentKey k;
    std::string value, layer;
    if (!get(p + "Name", k.name)) break;
    if (!get(p + "LabelValue", value))
      throw InputError(path.string() + ": segment " + std::to_string(n) + " ('" + k.name + "') has no " + p + "LabelValue");
    k.value = static_cast<Label>(number(p + "LabelValue", value, 1, 65535));
    if (get(p + "Layer", layer)) k.layer = static_cast<int>(number(p + "Layer", layer, 0, 255));
    keys.push_back(k);
  }
  return keys;
}

}  // namespace

Segmentation readSegmentation(const std::filesystem::path& path,
                              const std::function<int(const std::string& name)>& priority) {
  requireInputFile(path, "labelmap");
  detail::registerImageIO();
  Segmentation out;
  // Segmentations are NRRD files; any other format is a plain labelmap.
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  itk::ImageIOBase::Pointer io;
  if (ext == ".nrrd" || ext == ".nhdr")
    io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::CommonEnums::IOFileMode::ReadMode);
  std::vector<SegmentKey> keys;
  unsigned components = 1;
  if (io) {
    const auto teem = detail::nrrdLock(path);
    LibraryMessages library;  // what teem says goes into readLabelImage's message, not onto stderr
    try {
      io->SetFileName(path.string());
      io->ReadImageInformation();
      keys = segmentKeys(io->GetMetaDataDictionary(), path);
      components = io->GetNumberOfComponents();
    } catch (const itk::ExceptionObject&) {
      io = nullptr;  // readLabelImage reports the broken header
    }
  }
  if (!io || components == 1) {
    out.labels = readLabelImage(path);
    for (const auto& k : keys)
      if (!out.names.emplace(k.value, k.name).second)
        throw InputError(path.string() + ": label value " + std::to_string(k.value) + " belongs to two segments");
    return out;
  }
  // Layers: one component per layer; a voxel is in segment s when its layer holds s's value.
  if (keys.empty())
    throw InputError(path.string() + ": " + std::to_string(components) +
                     " components per voxel but no segment keys: neither a labelmap nor a segmentation");
  if (io->GetNumberOfDimensions() != 3) throw InputError(path.string() + ": expected a 3-D segmentation");
  const auto ct = io->GetComponentType();
  if (ct == itk::IOComponentEnum::FLOAT || ct == itk::IOComponentEnum::DOUBLE)
    throw InputError(path.string() + ": wrong pixel type for a segmentation (floating point)");
  for (const auto& k : keys)
    if (k.layer >= static_cast<int>(components))
      throw InputError(path.string() + ": segment '" + k.name + "' is in layer " + std::to_string(k.layer) +
                       ", the file has " + std::to_string(components));
  // As for any image (readLabelImage): refused before ITK allocates what no memory holds.
  double bytes = 2.0 * sizeof(Label) * components;
  for (unsigned a = 0; a < 3; ++a) {
    if (io->GetDimensions(a) == 0 || io->GetDimensions(a) > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw InputError(path.string() + ": the header claims " + std::to_string(io->GetDimensions(a)) + " voxels along axis " +
                       std::to_string(a));
    bytes *= static_cast<double>(io->GetDimensions(a));
  }
  if (bytes > availableMemoryBytes())
    throw InputError(path.string() + ": the segmentation's " + std::to_string(components) +
                     " layers need more memory than is available");
  detail::checkPayload(path);
  using Layers = itk::VectorImage<Label, 3>;
  auto reader = itk::ImageFileReader<Layers>::New();
  reader->SetFileName(path.string());
  {
    const auto teem = detail::nrrdLock(path);
    try {
      reader->Update();
    } catch (const itk::ExceptionObject& e) {
      throw InputError("cannot read segmentation data of " + path.string() + " (truncated or corrupt?): " +
                       detail::itkReason(e));
    }
  }
  const Layers* layers = reader->GetOutput();
  out.layers = static_cast<int>(components);
  out.labels.geometry = detail::itkGeometry(layers);
  const std::size_t voxels = out.labels.geometry.voxelCount();
  out.labels.data.assign(voxels, 0);
  std::vector<int> rank(keys.size());
  for (std::size_t s = 0; s < keys.size(); ++s) {
    rank[s] = priority(keys[s].name);
    out.names[static_cast<Label>(s + 1)] = keys[s].name;
  }
  const Label* buffer = layers->GetBufferPointer();
  for (std::size_t v = 0; v < voxels; ++v) {
    int best = -1;
    for (std::size_t s = 0; s < keys.size(); ++s)
      if (buffer[v * components + static_cast<std::size_t>(keys[s].layer)] == keys[s].value &&
          (best < 0 || rank[s] >= rank[static_cast<std::size_t>(best)]))
        best = static_cast<int>(s);
    if (best >= 0) out.labels.data[v] = static_cast<Label>(best + 1);
  }
  return out;
}

void writeSegmentation(const LabelImage& labels, const std::vector<SegmentInfo>& segments,
                       const std::filesystem::path& path) {
  detail::registerImageIO();
  const auto& g = labels.geometry;
  // Voxel extent of each label (Slicer wants it per segment).
  struct Box { std::array<int, 3> lo{1 << 30, 1 << 30, 1 << 30}, hi{-1, -1, -1}; };
  std::vector<Box> box(65536);
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        Box& b = box[labels.data[g.linear(i, j, k)]];
        const int ijk[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) {
          b.lo[a] = std::min(b.lo[a], ijk[a]);
          b.hi[a] = std::max(b.hi[a], ijk[a]);
        }
      }

  // Every label value present gets a segment: the named ones as given, the rest "label<N>".
  std::vector<SegmentInfo> written;
  std::vector<char> listed(box.size(), 0);
  for (const auto& s : segments) {
    if (s.value == 0 || box[s.value].hi[0] < 0 || listed[s.value]) continue;
    listed[s.value] = 1;
    written.push_back(s);
  }
  for (std::size_t v = 1; v < box.size(); ++v)
    if (box[v].hi[0] >= 0 && !listed[v]) written.push_back({static_cast<Label>(v), "label" + std::to_string(v), {128, 128, 128}});
  // Slicer's reader crops every segment of a shared layer to the first segment's Extent (its
  // writer gives all of them the layer's common extent): write the union of the boxes, the
  // extent of every non-zero voxel, for each segment, so that none loses voxels.
  Box layer;
  for (const auto& s : written)
    for (int a = 0; a < 3; ++a) {
      layer.lo[a] = std::min(layer.lo[a], box[s.value].lo[a]);
      layer.hi[a] = std::max(layer.hi[a], box[s.value].hi[a]);
    }
  char extent[128];
  std::snprintf(extent, sizeof extent, "%d %d %d %d %d %d", layer.lo[0], layer.hi[0], layer.lo[1], layer.hi[1],
                layer.lo[2], layer.hi[2]);

  auto img = detail::toItk(labels);
  auto& dict = img->GetMetaDataDictionary();
  auto put = [&](const std::string& k, const std::string& v) {
    itk::EncapsulateMetaData<std::string>(dict, k, v);
  };
  put("Segmentation_MasterRepresentation", "Binary labelmap");
  put("Segmentation_ContainedRepresentationNames", "Binary labelmap|");
  put("Segmentation_ReferenceImageExtentOffset", "0 0 0");
  int n = 0;
  for (const auto& s : written) {
    const std::string p = "Segment" + std::to_string(n++) + "_";
    char color[64];
    std::snprintf(color, sizeof color, "%.6g %.6g %.6g", s.color[0] / 255.0, s.color[1] / 255.0,
                  s.color[2] / 255.0);
    put(p + "ID", "Segment_" + std::to_string(s.value));
    put(p + "Name", s.name);
    put(p + "Color", color);
    put(p + "ColorAutoGenerated", "0");
    put(p + "LabelValue", std::to_string(s.value));
    put(p + "Layer", "0");
    put(p + "Extent", extent);
    put(p + "NameAutoGenerated", "0");
    put(p + "Tags", "|");
  }
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    auto writer = itk::ImageFileWriter<itk::Image<Label, 3>>::New();
    writer->SetFileName(tmp.string());
    writer->SetInput(img);
    writer->SetUseCompression(true);
    const auto teem = detail::nrrdLock(path);
    try {
      writer->Update();
    } catch (const itk::ExceptionObject& e) {
      throw OutputError("cannot write segmentation " + path.string() + ": " + detail::itkReason(e));
    }
  });
}

}  // namespace brainshift
