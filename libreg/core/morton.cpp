#include "core/morton.h"

namespace brainshift {

namespace {
// Spreads the low 21 bits of x to every third bit.
std::uint64_t spread3(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}
}  // namespace

std::vector<std::uint64_t> mortonKeys(const Eigen::Matrix3Xd& c) {
  std::vector<std::uint64_t> key(static_cast<std::size_t>(c.cols()));
  if (c.cols() == 0) return key;
  const Eigen::Vector3d lo = c.rowwise().minCoeff(), hi = c.rowwise().maxCoeff();
  const Eigen::Vector3d scale = (hi - lo).cwiseMax(1e-300).cwiseInverse() * 2097151.0;
  for (Eigen::Index e = 0; e < c.cols(); ++e) {
    const Eigen::Vector3d q = (c.col(e) - lo).cwiseProduct(scale);
    key[static_cast<std::size_t>(e)] = spread3(static_cast<std::uint64_t>(q.x())) |
                                       spread3(static_cast<std::uint64_t>(q.y())) << 1 |
                                       spread3(static_cast<std::uint64_t>(q.z())) << 2;
  }
  return key;
}

}  // namespace brainshift
