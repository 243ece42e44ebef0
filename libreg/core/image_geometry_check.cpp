#include "core/image_geometry_check.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace brainshift {

void requireUsableGeometry(const ImageGeometry& g, const std::string& source) {
  const Eigen::Vector3d& s = g.spacing;
  if (!s.allFinite() || !(s.minCoeff() > 0)) {
    std::ostringstream m;
    m << source << ": voxel spacing (" << s.x() << ", " << s.y() << ", " << s.z()
      << ") mm must be finite and > 0 along every axis";
    throw InputError(m.str());
  }
  if (!g.origin.allFinite()) throw InputError(source + ": image origin is not finite");
  if (!g.direction.allFinite()) throw InputError(source + ": direction matrix is not finite");
  const double deviation = (g.direction.transpose() * g.direction - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(deviation <= kDirectionOrthonormalTolerance)) {
    std::ostringstream m;
    m << source << ": direction matrix is not orthonormal (largest |DᵀD − I| entry " << deviation << " > "
      << kDirectionOrthonormalTolerance << ")";
    throw InputError(m.str());
  }
}

namespace {
// Axis-aligned LPS box of a grid's voxel corners, mm.
void physicalBox(const ImageGeometry& g, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = Eigen::Vector3d::Constant(INFINITY);
  hi = Eigen::Vector3d::Constant(-INFINITY);
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d ijk((c & 1) ? g.size[0] - 0.5 : -0.5, (c & 2) ? g.size[1] - 0.5 : -0.5,
                              (c & 4) ? g.size[2] - 0.5 : -0.5);
    const Eigen::Vector3d x = g.indexToPhysical(ijk);
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
}
}  // namespace

void requireOverlap(const ImageGeometry& a, const std::string& sourceA, const ImageGeometry& b,
                    const std::string& sourceB) {
  Eigen::Vector3d aLo, aHi, bLo, bHi;
  physicalBox(a, aLo, aHi);
  physicalBox(b, bLo, bHi);
  if ((aLo.array() < bHi.array()).all() && (bLo.array() < aHi.array()).all()) return;
  std::ostringstream m;
  m.precision(4);
  m << sourceA << " and " << sourceB << " do not overlap in physical (LPS) space: boxes (" << aLo.transpose() << ")..("
    << aHi.transpose() << ") and (" << bLo.transpose() << ")..(" << bHi.transpose()
    << ") mm; check their origins and that both are images of this case";
  throw InputError(m.str());
}

}  // namespace brainshift
