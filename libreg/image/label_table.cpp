#include "image/label_table.h"

#include <itkImageIOFactory.h>
#include <itkMetaDataObject.h>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "image/itk_bridge.h"

namespace brainshift {

std::map<Label, std::string> readColourTable(const std::filesystem::path& path) {
  requireInputFile(path, "colour table");
  std::ifstream in(path);
  if (!in) throw InputError("cannot open colour table " + path.string());
  std::map<Label, std::string> names;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    long value = -1;
    std::string name;
    const std::string where = path.string() + " line " + std::to_string(number);
    if (!(fields >> value >> name)) throw InputError(where + ": expected 'value name R G B A', found '" + line + "'");
    if (value < 0 || value > 65535) throw InputError(where + ": label value " + std::to_string(value) + " is not in 0..65535");
    if (!names.emplace(static_cast<Label>(value), name).second)
      throw InputError(where + ": label value " + std::to_string(value) + " is listed twice");
  }
  if (names.empty()) throw InputError(path.string() + ": the colour table has no entry");
  return names;
}

std::map<Label, std::string> readSegmentNames(const std::filesystem::path& path) {
  requireInputFile(path, "labelmap");
  detail::registerImageIO();
  auto io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::CommonEnums::IOFileMode::ReadMode);
  if (!io) return {};  // not an image ITK knows: readLabelImage says why
  const auto teem = detail::nrrdLock(path);
  try {
    io->SetFileName(path.string());
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject&) {
    return {};  // readLabelImage reports the broken header
  }
  const auto& dict = io->GetMetaDataDictionary();
  auto get = [&](const std::string& key, std::string& value) {
    return itk::ExposeMetaData<std::string>(dict, key, value);
  };
  std::map<Label, std::string> names;
  for (int n = 0;; ++n) {
    const std::string p = "Segment" + std::to_string(n) + "_";
    std::string name, value, layer;
    if (!get(p + "Name", name)) break;
    if (!get(p + "LabelValue", value))
      throw InputError(path.string() + ": segment " + std::to_string(n) + " ('" + name + "') has no " + p + "LabelValue");
    if (get(p + "Layer", layer) && layer != "0")
      throw InputError(path.string() + ": segment '" + name + "' is in layer " + layer +
                       ": the segments overlap (a multi-layer segmentation is not a labelmap); in Slicer, "
                       "make them non-overlapping (Segment Editor masking) or export a labelmap");
    long v = -1;
    try {
      v = std::stol(value);
    } catch (const std::exception&) {
    }
    if (v < 1 || v > 65535)
      throw InputError(path.string() + ": " + p + "LabelValue '" + value + "' is not a label value 1..65535");
    if (!names.emplace(static_cast<Label>(v), name).second)
      throw InputError(path.string() + ": label value " + value + " belongs to two segments");
  }
  return names;
}

}  // namespace brainshift
