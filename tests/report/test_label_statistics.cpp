#include "report/label_statistics.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "report_test_util.h"

namespace brainshift {
namespace {

const Eigen::Vector3d kCentre(12.3, -40.7, 25.1);

TEST(LabelStatistics, BallCentreOfGravityOnObliqueGrid) {
  const auto g = test::obliqueGrid(kCentre);
  const auto img = test::ball(g, kCentre, 12.0, 3);
  const auto s = labelStatistics(img, 3, "ball");
  // COG within 0.1 voxel of the centre: orientation, origin and spacing all enter.
  EXPECT_LT((s.centroid - kCentre).norm(), 0.1 * g.spacing.minCoeff());
  EXPECT_EQ(s.label, 3);
  EXPECT_NEAR(s.volumeMm3, s.voxels * g.voxelVolume(), 1e-6 * s.volumeMm3);
  // Digital ball volume matches 4/3 π r³ to the discretisation error (≈ surface × small).
  EXPECT_NEAR(s.volumeMm3, 4.0 / 3.0 * M_PI * 12.0 * 12.0 * 12.0, 0.02 * s.volumeMm3);
}

TEST(LabelStatistics, ShiftOfTranslatedBallEqualsTranslation) {
  const auto g = test::obliqueGrid(kCentre, 56);
  const Eigen::Vector3d t(4.2, -3.1, 2.6);
  const auto img = test::ball(g, kCentre, 9.0, 2);
  const auto before = labelStatistics(img, 2, "before").centroid;
  const auto moved = test::ball(g, kCentre + t, 9.0, 2);
  const auto after = labelStatistics(moved, 2, "after").centroid;
  EXPECT_LT(((after - before) - t).norm(), 0.1 * g.spacing.minCoeff());
}

TEST(LabelStatistics, AllLabelsListed) {
  const auto g = test::axisGrid({0, 0, 0}, 40);
  LabelImage img = test::ball(g, {10, 10, 10}, 5, 1);
  test::addBall(img, {28, 28, 28}, 4, 7);
  const auto all = labelStatistics(img);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_LT((all.at(1).centroid - Eigen::Vector3d(10, 10, 10)).norm(), 1e-9);  // symmetric on the lattice
  EXPECT_LT((all.at(7).centroid - Eigen::Vector3d(28, 28, 28)).norm(), 1e-9);
}

TEST(LabelStatistics, EmptyLabelNamesSourceAndLabel) {
  const auto img = test::ball(test::axisGrid({0, 0, 0}, 20), {10, 10, 10}, 4, 1);
  try {
    labelStatistics(img, 3, "intraop.nrrd");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(test::contains(e.what(), "intraop.nrrd")) << e.what();
    EXPECT_TRUE(test::contains(e.what(), "label 3")) << e.what();
  }
}

}  // namespace
}  // namespace brainshift
