#include "report/label_overlap.h"

#include <itkBinaryContourImageFilter.h>
#include <itkBinaryThresholdImageFilter.h>
#include <itkHausdorffDistanceImageFilter.h>
#include <itkIdentityTransform.h>
#include <itkImageRegionConstIterator.h>
#include <itkImageRegionConstIteratorWithIndex.h>
#include <itkLabelOverlapMeasuresImageFilter.h>
#include <itkNearestNeighborInterpolateImageFunction.h>
#include <itkRegionOfInterestImageFilter.h>
#include <itkResampleImageFilter.h>
#include <itkSignedMaurerDistanceMapImageFilter.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "image/itk_bridge.h"

namespace brainshift {
namespace {

using ItkLabels = itk::Image<Label, 3>;
using Mask = itk::Image<unsigned char, 3>;
using Distance = itk::Image<float, 3>;

ItkLabels::Pointer resampleNearestOnto(const ItkLabels* moving, const ItkLabels* reference) {
  auto resample = itk::ResampleImageFilter<ItkLabels, ItkLabels>::New();
  resample->SetInput(moving);
  resample->SetTransform(itk::IdentityTransform<double, 3>::New());
  resample->SetInterpolator(itk::NearestNeighborInterpolateImageFunction<ItkLabels, double>::New());
  resample->SetOutputParametersFromImage(reference);
  resample->SetDefaultPixelValue(0);
  resample->Update();
  return resample->GetOutput();
}

Mask::Pointer maskOf(const ItkLabels* labels, Label label) {
  auto threshold = itk::BinaryThresholdImageFilter<ItkLabels, Mask>::New();
  threshold->SetInput(labels);
  threshold->SetLowerThreshold(label);
  threshold->SetUpperThreshold(label);
  threshold->SetInsideValue(1);
  threshold->SetOutsideValue(0);
  threshold->Update();
  return threshold->GetOutput();
}

Mask::Pointer boundaryOf(const Mask* mask) {
  auto contour = itk::BinaryContourImageFilter<Mask, Mask>::New();
  contour->SetInput(mask);
  contour->SetForegroundValue(1);
  contour->SetBackgroundValue(0);
  contour->SetFullyConnected(false);  // face neighbours: a voxel touching the outside by a face
  contour->Update();
  return contour->GetOutput();
}

Distance::Pointer signedDistanceOf(const Mask* mask) {
  auto dist = itk::SignedMaurerDistanceMapImageFilter<Mask, Distance>::New();
  dist->SetInput(mask);
  dist->SetBackgroundValue(0);
  dist->SetUseImageSpacing(true);
  dist->SetSquaredDistance(false);
  dist->SetInsideIsPositive(false);
  dist->Update();
  return dist->GetOutput();
}

// Appends |distance| at every boundary voxel.
void collect(const Mask* boundary, const Distance* distance, std::vector<double>& out) {
  itk::ImageRegionConstIterator<Mask> b(boundary, boundary->GetLargestPossibleRegion());
  itk::ImageRegionConstIterator<Distance> d(distance, distance->GetLargestPossibleRegion());
  for (; !b.IsAtEnd(); ++b, ++d)
    if (b.Get()) out.push_back(std::abs(static_cast<double>(d.Get())));
}

std::size_t count(const Mask* mask) {
  std::size_t n = 0;
  itk::ImageRegionConstIterator<Mask> it(mask, mask->GetLargestPossibleRegion());
  for (; !it.IsAtEnd(); ++it) n += it.Get() != 0;
  return n;
}

// Bounding box of the non-zero voxels of a and b, grown by `pad` voxels (clipped to the
// image), so the distance maps and contours cost the structure's size, not the image's.
Mask::RegionType boundingRegion(const Mask* a, const Mask* b, int pad) {
  const auto full = a->GetLargestPossibleRegion();
  itk::Index<3> lo, hi;
  for (unsigned d = 0; d < 3; ++d) {
    lo[d] = full.GetIndex(d) + static_cast<itk::IndexValueType>(full.GetSize(d));
    hi[d] = full.GetIndex(d) - 1;
  }
  for (const Mask* m : {a, b}) {
    itk::ImageRegionConstIteratorWithIndex<Mask> it(m, full);
    for (; !it.IsAtEnd(); ++it)
      if (it.Get())
        for (unsigned d = 0; d < 3; ++d) {
          lo[d] = std::min(lo[d], it.GetIndex()[d]);
          hi[d] = std::max(hi[d], it.GetIndex()[d]);
        }
  }
  Mask::RegionType region;
  for (unsigned d = 0; d < 3; ++d) {
    const auto first = std::max(full.GetIndex(d), lo[d] - pad);
    const auto last = std::min(full.GetIndex(d) + static_cast<itk::IndexValueType>(full.GetSize(d)) - 1, hi[d] + pad);
    region.SetIndex(d, first);
    region.SetSize(d, static_cast<itk::SizeValueType>(last - first + 1));
  }
  return region;
}

Mask::Pointer crop(const Mask* m, const Mask::RegionType& region) {
  auto roi = itk::RegionOfInterestImageFilter<Mask, Mask>::New();
  roi->SetInput(m);
  roi->SetRegionOfInterest(region);
  roi->Update();
  return roi->GetOutput();
}

}  // namespace

bool sameGrid(const ImageGeometry& a, const ImageGeometry& b) {
  return a.size == b.size && (a.origin - b.origin).cwiseAbs().maxCoeff() < 1e-6 &&
         (a.spacing - b.spacing).cwiseAbs().maxCoeff() < 1e-6 &&
         (a.direction - b.direction).cwiseAbs().maxCoeff() < 1e-6;
}

LabelOverlap labelOverlap(const LabelImage& a, const LabelImage& b, Label label, const std::string& nameA,
                          const std::string& nameB, bool itkCrossCheck) {
  if (a.data.empty() || a.data.size() != a.geometry.voxelCount())
    throw InputError(nameA + ": empty or inconsistent labelmap");
  if (b.data.empty() || b.data.size() != b.geometry.voxelCount())
    throw InputError(nameB + ": empty or inconsistent labelmap");
  auto itkA = detail::toItk(a);
  ItkLabels::Pointer itkB = detail::toItk(b);
  if (!sameGrid(a.geometry, b.geometry)) itkB = resampleNearestOnto(itkB, itkA);

  const auto fullA = maskOf(itkA, label);
  const auto fullB = maskOf(itkB, label);
  const std::string what = "label " + std::to_string(label);
  if (count(fullA) == 0) throw InputError(nameA + ": " + what + " has no voxel");
  if (count(fullB) == 0)
    throw InputError(nameB + ": " + what + " has no voxel" +
                     (sameGrid(a.geometry, b.geometry) ? "" : " on the grid of " + nameA));
  // Two background voxels around both masks keep every boundary voxel a real one.
  const auto region = boundingRegion(fullA, fullB, 2);
  const auto maskA = crop(fullA, region);
  const auto maskB = crop(fullB, region);

  LabelOverlap out;
  out.label = label;

  auto overlap = itk::LabelOverlapMeasuresImageFilter<Mask>::New();
  overlap->SetSourceImage(maskA);
  overlap->SetTargetImage(maskB);
  overlap->Update();
  out.dice = overlap->GetDiceCoefficient(1);

  std::vector<double> d;
  collect(boundaryOf(maskA), signedDistanceOf(maskB), d);
  collect(boundaryOf(maskB), signedDistanceOf(maskA), d);
  out.boundaryVoxels = d.size();
  // Nearest-rank percentile: the smallest distance ≥ 95 % of the pooled set.
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(d.size()))) - 1;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(rank), d.end());
  out.hausdorff95Mm = d[rank];
  out.hausdorffMaxMm = *std::max_element(d.begin(), d.end());
  if (!itkCrossCheck) return out;

  auto hausdorff = itk::HausdorffDistanceImageFilter<Mask, Mask>::New();
  hausdorff->SetInput1(maskA);
  hausdorff->SetInput2(maskB);
  hausdorff->SetUseImageSpacing(true);
  hausdorff->Update();
  out.hausdorffItkMm = hausdorff->GetHausdorffDistance();
  return out;
}

}  // namespace brainshift
