// estimateTetCount: labels' volume over the regular-tet volume of their sizes, balls added;
// an overestimate of what CGAL makes.
#include <gtest/gtest.h>

#include <cmath>

#include "mesh/image_mesher.h"
#include "mesh/tet_count_estimate.h"

using namespace brainshift;

namespace {

// A 2 mm-voxel grid, 10³ voxels: label 1 in the lower half (k < 5), label 2 in the upper.
LabelImage twoSlabs() {
  LabelImage img;
  img.geometry.size = {10, 10, 10};
  img.geometry.spacing = Eigen::Vector3d::Constant(2.0);
  img.data.resize(img.geometry.voxelCount());
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) img.data[img.geometry.linear(i, j, k)] = k < 5 ? 1 : 2;
  return img;
}

}  // namespace

TEST(TetCountEstimate, RegularTetVolume) {
  EXPECT_NEAR(regularTetVolume(1.0), 1.0 / (6.0 * std::sqrt(2.0)), 1e-15);
  EXPECT_NEAR(regularTetVolume(3.0), 27.0 * regularTetVolume(1.0), 1e-12);
}

TEST(TetCountEstimate, LabelsAndBallsAddTheirVolumeOverTheirSize) {
  const LabelImage img = twoSlabs();  // 4000 mm³ per label
  ImageMeshOptions o;
  o.sizeMm = 2.0;
  o.labelSizeMm = {{2, 1.0}};
  TetCountEstimate e = estimateTetCount(img, {1, 2}, o);
  const double t1 = 4000 / regularTetVolume(2.0), t2 = 4000 / regularTetVolume(1.0);
  EXPECT_NEAR(e.tets, t1 + t2, 1e-6 * e.tets);
  EXPECT_NEAR(e.largestPartTets, t2, 1e-6 * t2);
  EXPECT_FALSE(e.largestPartIsBall);
  EXPECT_EQ(e.largestPartLabel, 2);
  EXPECT_EQ(e.largestPartSizeMm, 1.0);
  // only the meshed labels count
  EXPECT_NEAR(estimateTetCount(img, {1}, o).tets, t1, 1e-6 * t1);
  // a ball's volume, capped at the meshed volume, over its size
  o.refine.push_back({Eigen::Vector3d::Zero(), 1000.0, 0.5});
  e = estimateTetCount(img, {1}, o);
  EXPECT_NEAR(e.tets, t1 + 4000 / regularTetVolume(0.5), 1e-6 * e.tets);
  EXPECT_TRUE(e.largestPartIsBall);
  EXPECT_EQ(e.largestPartSizeMm, 0.5);
}

// CGAL bounds the circumradius: its tets are larger than regular tets whose edge is the
// size, so the estimate stays above the count it makes.
TEST(TetCountEstimate, OverestimatesCgal) {
  const LabelImage img = twoSlabs();
  ImageMeshOptions o;
  o.sizeMm = 3.0;
  const double predicted = estimateTetCount(img, {1, 2}, o).tets;
  const int made = meshLabelImage(img, o).tetCount();
  std::printf("  predicted %.0f tets, CGAL made %d\n", predicted, made);
  EXPECT_GT(predicted, made);
}
