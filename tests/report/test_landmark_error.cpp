#include "report/landmark_error.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "report_test_util.h"

namespace brainshift {
namespace {

// Resampling field of the affine map φ(X) = X + A X + t on `g`: d(y) = φ⁻¹(y) − y.
// Trilinear interpolation reproduces it exactly, so the inversion is the only error.
DisplacementImage affineField(const ImageGeometry& g, const Eigen::Matrix3d& A, const Eigen::Vector3d& t) {
  DisplacementImage f;
  f.geometry = g;
  f.data.resize(g.voxelCount());
  const Eigen::Matrix3d inv = (Eigen::Matrix3d::Identity() + A).inverse();
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const Eigen::Vector3d y = g.indexToPhysical(Eigen::Vector3d(i, j, k));
        f.data[g.linear(i, j, k)] = (inv * (y - t) - y).cast<float>();
      }
  return f;
}

TEST(LandmarkError, AffineMotionGivesTreOfTheObservationNoise) {
  const auto g = test::obliqueGrid({0, 0, 0}, 40, 20, {1.5, 1.5, 1.5});
  Eigen::Matrix3d A;
  A << 0.04, -0.03, 0.01, 0.02, -0.05, 0.03, -0.01, 0.02, 0.03;
  const Eigen::Vector3d t(3, -2, 5);
  const auto field = affineField(g, A, t);
  PointList preop{"preop", {}}, intraop{"intraop", {}};
  const Eigen::Vector3d noise(0.3, -0.4, 0);  // |noise| = 0.5 mm on landmark "b"
  const std::vector<Eigen::Vector3d> ps = {{5, 2, -3}, {-8, 6, 1}, {0, -10, 7}};
  for (std::size_t n = 0; n < ps.size(); ++n) {
    const std::string label(1, static_cast<char>('a' + n));
    preop.points.push_back({label, ps[n], ""});
    Eigen::Vector3d y = ps[n] + A * ps[n] + t + (label == "b" ? noise : Eigen::Vector3d::Zero());
    intraop.points.insert(intraop.points.begin(), {label, y, ""});  // reversed order: pairing is by label
  }
  const auto errors = landmarkErrors(preop, intraop, field, "preop.mrk.json", "intraop.mrk.json");
  ASSERT_EQ(errors.size(), 3u);
  for (const auto& e : errors) {
    EXPECT_TRUE(e.converged);
    EXPECT_NEAR(e.treMm, e.label == "b" ? 0.5 : 0.0, 2e-3) << e.label;
    EXPECT_LT((e.predicted - (e.preop + A * e.preop + t)).norm(), 2e-3) << e.label;
    EXPECT_NEAR(e.shiftMm, (e.observed - e.preop).norm(), 1e-12);
  }
  const auto s = treSummary(errors);
  EXPECT_EQ(s.count, 3u);
  EXPECT_NEAR(s.maxMm, 0.5, 2e-3);
  EXPECT_NEAR(s.meanMm, 0.5 / 3, 2e-3);
  EXPECT_GT(s.meanShiftMm, 4.0);  // without registration the error is the whole motion
}

TEST(LandmarkError, UnpairableListsAndOutsidePointsAreInputErrors) {
  const auto g = test::axisGrid({-10, -10, -10}, 21);
  const auto field = affineField(g, Eigen::Matrix3d::Zero(), {1, 0, 0});
  const PointList preop{"p", {{"a", {0, 0, 0}, ""}, {"b", {1, 1, 1}, ""}}};
  const PointList otherLabels{"q", {{"a", {1, 0, 0}, ""}, {"c", {2, 1, 1}, ""}}};
  try {
    landmarkErrors(preop, otherLabels, field, "pre.fcsv", "intra.fcsv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(test::contains(e.what(), "intra.fcsv")) << e.what();
    EXPECT_TRUE(test::contains(e.what(), "\"b\"")) << e.what();
  }
  const PointList unlabelled{"q", {{"", {1, 0, 0}, ""}}};
  EXPECT_THROW(landmarkErrors(preop, unlabelled, field, "pre.fcsv", "intra.fcsv"), InputError);
  const PointList far{"p", {{"a", {50, 0, 0}, ""}, {"b", {1, 1, 1}, ""}}};
  try {
    landmarkErrors(far, preop, field, "pre.fcsv", "intra.fcsv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(test::contains(e.what(), "\"a\"")) << e.what();
  }
}

}  // namespace
}  // namespace brainshift
