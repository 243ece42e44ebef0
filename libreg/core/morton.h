#pragma once
// Morton (Z-order) keys of points: sorting by them keeps points that are close in space
// close in memory, which is what the element loops' gathers and scatters need.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace brainshift {

/// 63-bit Morton key of each column of `points` (21 bits per axis over their bounding box).
std::vector<std::uint64_t> mortonKeys(const Eigen::Matrix3Xd& points);

}  // namespace brainshift
