#include "report/label_statistics.h"

#include <itkLabelImageToShapeLabelMapFilter.h>

#include "core/error.h"
#include "image/itk_bridge.h"

namespace brainshift {

std::map<Label, LabelStatistics> labelStatistics(const LabelImage& labels) {
  using ItkLabels = itk::Image<Label, 3>;
  using Filter = itk::LabelImageToShapeLabelMapFilter<ItkLabels>;
  if (labels.data.size() != labels.geometry.voxelCount() || labels.data.empty())
    throw InputError("labelStatistics: empty or inconsistent labelmap");
  auto filter = Filter::New();
  filter->SetInput(detail::toItk(labels));
  filter->SetBackgroundValue(0);
  filter->SetComputePerimeter(false);  // perimeter is costly and unused
  filter->Update();
  std::map<Label, LabelStatistics> out;
  const auto* map = filter->GetOutput();
  for (unsigned n = 0; n < map->GetNumberOfLabelObjects(); ++n) {
    const auto* obj = map->GetNthLabelObject(n);
    LabelStatistics s;
    s.label = obj->GetLabel();
    s.voxels = obj->GetNumberOfPixels();
    s.volumeMm3 = obj->GetPhysicalSize();
    const auto c = obj->GetCentroid();  // physical point: direction and origin applied
    s.centroid = {c[0], c[1], c[2]};
    out[s.label] = s;
  }
  return out;
}

LabelStatistics labelStatistics(const LabelImage& labels, Label label, const std::string& source) {
  const auto all = labelStatistics(labels);
  const auto it = all.find(label);
  if (it == all.end())
    throw InputError(source + ": label " + std::to_string(label) + " has no voxel");
  return it->second;
}

}  // namespace brainshift
