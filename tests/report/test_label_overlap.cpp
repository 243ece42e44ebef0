#include "report/label_overlap.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "report_test_util.h"

namespace brainshift {
namespace {

const Eigen::Vector3d kCentre(-20.4, 31.2, 8.9);

// Volume of the intersection of two balls of radius R whose centres are d apart.
double lensVolume(double R, double d) { return M_PI * (4 * R + d) * (2 * R - d) * (2 * R - d) / 12; }

TEST(LabelOverlap, IdenticalLabelsGiveDiceOneAndZeroDistance) {
  const auto g = test::obliqueGrid(kCentre, 40);
  const auto a = test::ball(g, kCentre, 10, 3);
  const auto o = labelOverlap(a, a, 3, "A", "B");
  EXPECT_DOUBLE_EQ(o.dice, 1.0);
  // Float distance maps on an oblique grid leave round-off of ~1e-6 mm on the boundary.
  EXPECT_NEAR(o.hausdorff95Mm, 0.0, 1e-4);
  EXPECT_NEAR(o.hausdorffMaxMm, 0.0, 1e-4);
  EXPECT_NEAR(o.hausdorffItkMm, 0.0, 1e-4);
}

TEST(LabelOverlap, OffsetBallsDiceMatchesLensVolume) {
  const double R = 10;
  const auto g = test::obliqueGrid(kCentre, 52, 25, {0.8, 0.8, 0.8});
  for (double d : {3.0, 7.5, 12.0}) {
    const Eigen::Vector3d shift = d * Eigen::Vector3d(1, -2, 0.5).normalized();
    const auto a = test::ball(g, kCentre - shift / 2, R, 2);
    const auto b = test::ball(g, kCentre + shift / 2, R, 2);
    const double expected = lensVolume(R, d) / (4.0 / 3.0 * M_PI * R * R * R);  // 2V∩ / (V + V)
    const auto o = labelOverlap(a, b, 2, "A", "B");
    // Voxel discretisation: surface voxels of 0.8 mm on R = 10 mm balls move Dice by ~1 %.
    EXPECT_NEAR(o.dice, expected, 0.015) << "d = " << d;
    // Offset balls: the farthest boundary points are d apart (one cap to the other).
    EXPECT_NEAR(o.hausdorffMaxMm, d, 0.8) << "d = " << d;
  }
}

TEST(LabelOverlap, ConcentricBallsHausdorffIsRadiusDifference) {
  // Anisotropic spacing: a filter that ignored spacing would be off by up to 50 %.
  for (const Eigen::Vector3d& spacing : {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0.7, 1.0, 1.5)}) {
    const auto g = test::obliqueGrid(kCentre, 64, 25, spacing);
    const auto a = test::ball(g, kCentre, 8, 1);
    const auto b = test::ball(g, kCentre, 14, 1);
    const auto o = labelOverlap(a, b, 1, "A", "B");
    const double h = spacing.maxCoeff();
    EXPECT_NEAR(o.hausdorff95Mm, 6.0, h) << spacing.transpose();
    EXPECT_NEAR(o.hausdorffMaxMm, 6.0, h) << spacing.transpose();
    EXPECT_LE(o.hausdorff95Mm, o.hausdorffMaxMm);
    EXPECT_NEAR(o.hausdorffItkMm, o.hausdorffMaxMm, h);  // ITK's filter as a cross-check
    // Dice of nested balls: 2 r1³ / (r1³ + r2³).
    EXPECT_NEAR(o.dice, 2 * 512.0 / (512.0 + 2744.0), 0.02);
  }
}

TEST(LabelOverlap, DifferentGridsAreResampledOntoTheFirst) {
  const auto ga = test::obliqueGrid(kCentre, 40, 25, {1, 1, 1});
  const auto gb = test::axisGrid(kCentre - Eigen::Vector3d::Constant(22.3), 64, 0.7);
  const auto a = test::ball(ga, kCentre, 10, 4);
  const auto b = test::ball(gb, kCentre, 10, 4);
  ASSERT_FALSE(sameGrid(ga, gb));
  const auto o = labelOverlap(a, b, 4, "A", "B");
  EXPECT_GT(o.dice, 0.95);
  EXPECT_LE(o.hausdorffMaxMm, 1.0 + 1e-9);  // nearest-neighbour resampling moves a boundary by < 1 voxel of A
}

TEST(LabelOverlap, EmptyLabelNamesImageAndLabel) {
  const auto g = test::axisGrid({0, 0, 0}, 24);
  const auto a = test::ball(g, {12, 12, 12}, 5, 3);
  const auto b = test::ball(g, {12, 12, 12}, 5, 2);
  try {
    labelOverlap(a, b, 3, "warped preop labelmap", "intraop.nrrd");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(test::contains(e.what(), "intraop.nrrd")) << e.what();
    EXPECT_TRUE(test::contains(e.what(), "label 3")) << e.what();
  }
  EXPECT_THROW(labelOverlap(b, a, 2, "A", "B"), InputError);
}

}  // namespace
}  // namespace brainshift
