// Fast image-meshing checks on a small two-label ball image.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "mesh/image_mesher.h"
#include "mesh/mesh_quality.h"
#include "mesh_test_util.h"

using namespace brainshift;

namespace {

// Ball of radius 12 (label 1) with a concentric ball of radius 6 (label 2), centred at the
// LPS point `centre`, sampled on a grid with the given direction.
LabelImage balls(const Eigen::Matrix3d& direction, const Eigen::Vector3d& centre) {
  LabelImage img;
  auto& g = img.geometry;
  g.size = {32, 32, 32};
  g.spacing = {1.0, 1.0, 1.0};
  g.direction = direction;
  g.origin = centre - direction * Eigen::Vector3d(15.5, 15.5, 15.5);
  img.data.resize(g.voxelCount());
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) {
        const double r = (g.indexToPhysical(Eigen::Vector3d(i, j, k)) - centre).norm();
        img.data[g.linear(i, j, k)] = r < 6 ? 2 : r < 12 ? 1 : 0;
      }
  return img;
}


}  // namespace

class BallMesh : public ::testing::TestWithParam<int> {};

// 0: identity; 1: oblique rotation; 2: a left-handed direction (one axis flipped).
TEST_P(BallMesh, LabelsVolumesOrientationAndPlace) {
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if (GetParam() == 1) D = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  if (GetParam() == 2) D(1, 1) = -1;
  const Eigen::Vector3d centre(-40.0, 25.0, 60.0);
  const LabelImage img = balls(D, centre);
  ImageMeshOptions o;
  o.sizeMm = 2.5;
  const TetMesh m = meshLabelImage(img, o);
  const MeshQuality q = measureQuality(m, &img);
  EXPECT_EQ(q.invalidTets, 0);
  for (int t = 0; t < m.tetCount(); ++t) ASSERT_GT(tetVolume(m, t), 0) << "tet " << t;
  ASSERT_EQ(q.perLabel.size(), 2u);
  EXPECT_NEAR(q.perLabel.at(1).meshMm3 / q.perLabel.at(1).voxelMm3, 1.0, 0.05);
  EXPECT_NEAR(q.perLabel.at(2).meshMm3 / q.perLabel.at(2).voxelMm3, 1.0, 0.08);
  // Both balls sit at the same LPS centre whatever the grid direction.
  EXPECT_LT((test::labelCentroid(m, 1) - centre).norm(), 0.3);
  EXPECT_LT((test::labelCentroid(m, 2) - centre).norm(), 0.3);
  // Interface facets between 1 and 2, exterior facets of 1, none of 2 against the outside.
  int f10 = 0, f12 = 0, f20 = 0;
  for (Eigen::Index f = 0; f < m.facets.cols(); ++f) {
    const int a = m.facetLabels(0, f), b = m.facetLabels(1, f);
    f10 += a == 1 && b == 0;
    f12 += a == 1 && b == 2;
    f20 += a == 2 && b == 0;
  }
  EXPECT_GT(f10, 100);
  EXPECT_GT(f12, 30);
  EXPECT_EQ(f20, 0);
}

INSTANTIATE_TEST_SUITE_P(Directions, BallMesh, ::testing::Values(0, 1, 2));

TEST(ImageMesher, BadRequestsAreInputErrorsNamingTheOption) {
  const LabelImage img = balls(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  ImageMeshOptions o;
  o.labels = {1, 9};
  try {
    meshLabelImage(img, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("label 9"), std::string::npos) << e.what();
  }
  o.labels = {1};
  o.labelSizeMm = {{2, 1.0}};
  EXPECT_THROW(meshLabelImage(img, o), InputError);  // size for a label that is not meshed
  LabelImage empty = img;
  std::fill(empty.data.begin(), empty.data.end(), 0);
  EXPECT_THROW(meshLabelImage(empty, ImageMeshOptions{}), InputError);
}

TEST(ImageMesher, SameInputGivesTheSameMesh) {
  const LabelImage img = balls(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  ImageMeshOptions o;
  o.sizeMm = 3;
  const TetMesh a = meshLabelImage(img, o), b = meshLabelImage(img, o);
  EXPECT_EQ(a.tets, b.tets);
  EXPECT_EQ(a.X, b.X);
}

TEST(ImageMesher, RefinementBallMeshesFinerInsideOnly) {
  const Eigen::Vector3d centre(-40.0, 25.0, 60.0);
  const LabelImage img = balls(Eigen::Matrix3d::Identity(), centre);
  ImageMeshOptions o;
  o.sizeMm = 4.0;
  const TetMesh coarse = meshLabelImage(img, o);
  const Eigen::Vector3d ballCentre = centre + Eigen::Vector3d(7, 0, 0);
  o.refine.push_back({ballCentre, 4.0, 1.2});
  const TetMesh fine = meshLabelImage(img, o);
  // Mean tet volume inside the ball / outside it (tets by centroid).
  auto meanVolumes = [&](const TetMesh& m) {
    double vin = 0, vout = 0;
    int nin = 0, nout = 0;
    for (int t = 0; t < m.tetCount(); ++t) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int a = 0; a < 4; ++a) c += m.X.col(m.tets(a, t)) / 4;
      if ((c - ballCentre).norm() < 3.0) vin += tetVolume(m, t), ++nin;
      else if ((c - ballCentre).norm() > 8.0) vout += tetVolume(m, t), ++nout;
    }
    return std::make_pair(nin ? vin / nin : 0.0, vout / nout);
  };
  const auto [coarseIn, coarseOut] = meanVolumes(coarse);
  const auto [fineIn, fineOut] = meanVolumes(fine);
  std::printf("  mean tet volume in / outside the ball: coarse %.2f / %.2f, refined %.2f / %.2f mm^3\n", coarseIn,
              coarseOut, fineIn, fineOut);
  EXPECT_LT(fineIn, 0.25 * coarseIn);       // (1.2/4)³ ≈ 0.03 ideally; grading softens it
  EXPECT_NEAR(fineOut / coarseOut, 1.0, 0.35);  // far from the ball the mesh stays coarse
  EXPECT_GT(fine.tetCount(), coarse.tetCount());
  o.refine.back().radiusMm = 0;
  EXPECT_THROW(meshLabelImage(img, o), InputError);
}

// CGAL's image wrapper crashes on a zero spacing: it is refused first, naming the labelmap.
TEST(ImageMesher, UnusableGeometryIsRefusedBeforeMeshing) {
  LabelImage img = balls(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  img.geometry.spacing.setZero();
  try {
    meshLabelImage(img, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("labelmap: voxel spacing (0, 0, 0)"), std::string::npos) << e.what();
  }
  img.geometry.spacing.setOnes();
  img.geometry.direction(0, 1) = 0.2;
  try {
    meshLabelImage(img, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("labelmap: direction matrix is not orthonormal"), std::string::npos) << e.what();
  }
}

// Sizes that predict more tets than maxPredictedTets are refused before CGAL runs, naming the
// option through ImageMeshOptions::names: the global size, a label's size, a refinement ball.
TEST(ImageMesher, SizesPredictingTooManyTetsAreRefusedNamingTheOption) {
  const LabelImage img = balls(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  auto refusal = [&](const ImageMeshOptions& o) -> std::string {
    try {
      meshLabelImage(img, o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  ImageMeshOptions o;
  o.sizeMm = 0.01;  // 7238 mm³ of balls: about 6e7 predicted tets
  std::string m = refusal(o);
  EXPECT_NE(m.find("--size-mm: cell size 0.01 mm predicts about"), std::string::npos) << m;
  EXPECT_NE(m.find("above the limit of 2e+07"), std::string::npos) << m;
  EXPECT_NE(m.find("raise the limit with --max-tets"), std::string::npos) << m;  // the override is named
  o.names.size = "scene.json: mesh.size_mm";
  EXPECT_NE(refusal(o).find("scene.json: mesh.size_mm: cell size"), std::string::npos);
  o.sizeMm = 3;
  o.labelSizeMm = {{2, 0.001}};
  o.names.labelSize = "scene.json: mesh.label_size_mm";
  m = refusal(o);
  EXPECT_NE(m.find("scene.json: mesh.label_size_mm (label 2): cell size 0.001 mm"), std::string::npos) << m;
  o.labelSizeMm.clear();
  o.refine.push_back({Eigen::Vector3d::Zero(), 5.0, 0.005});
  m = refusal(o);
  EXPECT_NE(m.find("refine (a refinement ball's size_mm): cell size 0.005 mm"), std::string::npos) << m;
  o.maxPredictedTets = 1e12;  // the limit is an option: raised, the same request is only checked
  o.refine.back().sizeMm = -1;
  EXPECT_NE(refusal(o).find("refine: a refinement ball needs"), std::string::npos);
}
