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

}  // namespace brainshift
