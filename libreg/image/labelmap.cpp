#include "image/labelmap.h"

#include <array>

#include "core/error.h"

namespace brainshift {

std::map<Label, std::size_t> labelVoxelCounts(const LabelImage& labels) {
  std::vector<std::size_t> hist(65536, 0);  // Label is 16-bit: a flat histogram is exact and fast
  for (Label v : labels.data) ++hist[v];
  std::map<Label, std::size_t> out;
  for (std::size_t l = 0; l < hist.size(); ++l)
    if (hist[l]) out[static_cast<Label>(l)] = hist[l];
  return out;
}

void requireLabels(const LabelImage& labels, const std::vector<Label>& required,
                   const std::string& source) {
  const auto counts = labelVoxelCounts(labels);
  for (Label l : required)
    if (!counts.count(l))
      throw InputError(source + ": label " + std::to_string(l) + " is absent from the labelmap");
}

}  // namespace brainshift
