#include "warp/vacated_gap.h"

#include "mesh/surface_projection.h"

namespace brainshift {

std::size_t fillVacatedGap(DisplacementImage& field, const std::vector<std::uint8_t>& vacated,
                           const TriangleSurface& outline, const VacatedGapOptions& options) {
  const ImageGeometry& g = field.geometry;
  std::vector<std::size_t> voxels;
  for (std::size_t v = 0; v < vacated.size(); ++v)
    if (vacated[v]) voxels.push_back(v);
  if (voxels.empty()) return 0;
  Eigen::Matrix3Xd x(3, static_cast<Eigen::Index>(voxels.size()));
  const auto nx = static_cast<std::size_t>(g.size[0]), nxy = nx * static_cast<std::size_t>(g.size[1]);
  for (std::size_t k = 0; k < voxels.size(); ++k) {
    const std::size_t v = voxels[k];
    x.col(static_cast<Eigen::Index>(k)) =
        g.indexToPhysical(Eigen::Vector3d(double(v % nx), double((v / nx) % g.size[1]), double(v / nxy)));
  }
  const std::vector<SurfaceProjection> p = projectOntoSurface(x, outline);
  for (std::size_t k = 0; k < voxels.size(); ++k) {
    const Eigen::Vector3d xk = x.col(static_cast<Eigen::Index>(k));
    const Eigen::Vector3d out = p[k].distance > 0 ? Eigen::Vector3d((p[k].closest - xk) / p[k].distance)
                                                  : Eigen::Vector3d::Zero();
    field.data[voxels[k]] = (p[k].closest + options.beyondMm * out - xk).cast<float>();
  }
  return voxels.size();
}

}  // namespace brainshift
