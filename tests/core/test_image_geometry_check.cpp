// requireUsableGeometry: zero, negative or non-finite spacings and non-orthonormal directions
// are InputErrors naming the source; valid grids (rotated, mirrored) pass.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/image_geometry_check.h"

using namespace brainshift;

namespace {

// The InputError message of requireUsableGeometry, or "" when it accepts the geometry.
std::string refusal(const ImageGeometry& g) {
  try {
    requireUsableGeometry(g, "labels.nrrd");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ImageGeometryCheck, AcceptsRotatedAndMirroredGrids) {
  ImageGeometry g;
  g.spacing = {0.5, 1.0, 2.5};
  EXPECT_EQ(refusal(g), "");
  g.direction = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  EXPECT_EQ(refusal(g), "");
  g.direction.col(1) *= -1;  // left-handed
  EXPECT_EQ(refusal(g), "");
}

TEST(ImageGeometryCheck, RefusesZeroNegativeAndNonFiniteSpacing) {
  for (const Eigen::Vector3d& s : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 1), Eigen::Vector3d(1, -1, 1),
                                  Eigen::Vector3d(1, 1, std::numeric_limits<double>::quiet_NaN()),
                                  Eigen::Vector3d(std::numeric_limits<double>::infinity(), 1, 1)}) {
    ImageGeometry g;
    g.spacing = s;
    const std::string m = refusal(g);
    EXPECT_NE(m.find("labels.nrrd"), std::string::npos) << m;
    EXPECT_NE(m.find("spacing"), std::string::npos) << m;
  }
}

TEST(ImageGeometryCheck, RefusesNonOrthonormalOrNonFiniteDirectionAndOrigin) {
  ImageGeometry g;
  g.direction(0, 1) = 0.1;  // sheared
  std::string m = refusal(g);
  EXPECT_NE(m.find("labels.nrrd: direction matrix is not orthonormal"), std::string::npos) << m;
  g.direction = Eigen::Matrix3d::Identity() * 2;  // orthogonal, not unit
  EXPECT_NE(refusal(g).find("not orthonormal"), std::string::npos);
  g.direction = Eigen::Matrix3d::Identity();
  g.direction(2, 2) = 1 + 1e-9;  // round-off of a written and re-read matrix passes
  EXPECT_EQ(refusal(g), "");
  g.direction(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(refusal(g).find("direction matrix is not finite"), std::string::npos);
  g.direction = Eigen::Matrix3d::Identity();
  g.origin.x() = std::numeric_limits<double>::infinity();
  EXPECT_NE(refusal(g).find("origin"), std::string::npos);
}
