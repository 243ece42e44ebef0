#include "report/landmark_error.h"

#include <itkVectorLinearInterpolateImageFunction.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/error.h"
#include "image/itk_bridge.h"

namespace brainshift {
namespace {

bool labelsUsable(const PointList& list) {
  std::set<std::string> seen;
  for (const auto& p : list.points)
    if (p.label.empty() || !seen.insert(p.label).second) return false;
  return true;
}

}  // namespace

std::vector<LandmarkError> landmarkErrors(const PointList& preop, const PointList& intraop,
                                          const DisplacementImage& field, const std::string& preopName,
                                          const std::string& intraopName) {
  // Pair the two lists.
  std::vector<std::pair<const MarkupPoint*, const MarkupPoint*>> pairs;
  if (labelsUsable(preop) && labelsUsable(intraop)) {
    std::map<std::string, const MarkupPoint*> byLabel;
    for (const auto& p : intraop.points) byLabel[p.label] = &p;
    for (const auto& p : preop.points) {
      const auto it = byLabel.find(p.label);
      if (it == byLabel.end())
        throw InputError(intraopName + ": no landmark labelled \"" + p.label + "\" (present in " + preopName + ")");
      pairs.emplace_back(&p, it->second);
    }
    if (pairs.size() != intraop.points.size())
      throw InputError(intraopName + ": has landmarks that " + preopName + " lacks");
  } else {
    if (preop.points.size() != intraop.points.size())
      throw InputError(preopName + " and " + intraopName + ": landmark counts differ (" +
                       std::to_string(preop.points.size()) + " vs " + std::to_string(intraop.points.size()) +
                       ") and labels are not unique, so they cannot be paired");
    for (std::size_t n = 0; n < preop.points.size(); ++n) pairs.emplace_back(&preop.points[n], &intraop.points[n]);
  }
  if (pairs.empty()) throw InputError(preopName + ": no landmark");

  using Field = itk::Image<itk::Vector<float, 3>, 3>;
  Image<itk::Vector<float, 3>> asItkVector;
  asItkVector.geometry = field.geometry;
  asItkVector.data.resize(field.data.size());
  for (std::size_t n = 0; n < field.data.size(); ++n)
    for (int a = 0; a < 3; ++a) asItkVector.data[n][a] = field.data[n][a];
  const Field::Pointer itkField = detail::toItk(asItkVector);
  auto interp = itk::VectorLinearInterpolateImageFunction<Field, double>::New();
  interp->SetInputImage(itkField);

  std::vector<LandmarkError> out;
  for (std::size_t n = 0; n < pairs.size(); ++n) {
    const auto& [pre, obs] = pairs[n];
    LandmarkError e;
    e.label = pre->label.empty() ? std::to_string(n + 1) : pre->label;
    e.preop = pre->lps;
    e.observed = obs->lps;
    e.shiftMm = (e.observed - e.preop).norm();
    // Fixed point y = p − d(y): a contraction when |∇d| < 1 (a non-folding map).
    Eigen::Vector3d y = e.preop;
    e.converged = false;
    for (int it = 0; it < 100; ++it) {
      Field::PointType q;
      for (int a = 0; a < 3; ++a) q[a] = y[a];
      if (!interp->IsInsideBuffer(q))
        throw InputError(preopName + ": landmark \"" + e.label + "\" maps outside the displacement field's grid");
      const auto d = interp->Evaluate(q);
      const Eigen::Vector3d next = e.preop - Eigen::Vector3d(d[0], d[1], d[2]);
      const double step = (next - y).norm();
      y = next;
      if (step < 1e-4) {
        e.converged = true;
        break;
      }
    }
    e.predicted = y;
    e.treMm = (e.predicted - e.observed).norm();
    out.push_back(e);
  }
  return out;
}

TreSummary treSummary(const std::vector<LandmarkError>& landmarks) {
  TreSummary s;
  s.count = landmarks.size();
  for (const auto& l : landmarks) {
    s.meanMm += l.treMm;
    s.meanShiftMm += l.shiftMm;
    s.maxMm = std::max(s.maxMm, l.treMm);
    s.maxShiftMm = std::max(s.maxShiftMm, l.shiftMm);
  }
  if (s.count) {
    s.meanMm /= static_cast<double>(s.count);
    s.meanShiftMm /= static_cast<double>(s.count);
  }
  return s;
}

}  // namespace brainshift
