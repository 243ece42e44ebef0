#include <gtest/gtest.h>

#include <cmath>

#include "mesh/mesh_quality.h"

using namespace brainshift;

namespace {
TetMesh singleTet(const Eigen::Matrix<double, 3, 4>& P) {
  TetMesh m;
  m.X = P;
  m.tets.resize(4, 1);
  m.tets.col(0) << 0, 1, 2, 3;
  m.labels.setConstant(1, 7);
  return m;
}
}  // namespace

TEST(MeshQuality, RegularTetHasTextbookAngles) {
  Eigen::Matrix<double, 3, 4> P;
  P << 1, 1, -1, -1,
       1, -1, 1, -1,
       1, -1, -1, 1;  // regular tet inscribed in a cube, edge 2√2
  TetMesh m = singleTet(P);
  if (tetVolume(m, 0) < 0) std::swap(m.tets(2, 0), m.tets(3, 0));
  const MeshQuality q = measureQuality(m);
  const double dihedral = std::acos(1.0 / 3.0) * 180 / M_PI;  // 70.53°
  EXPECT_NEAR(q.minDihedralDeg, dihedral, 1e-9);
  EXPECT_NEAR(q.maxDihedralDeg, dihedral, 1e-9);
  EXPECT_NEAR(q.maxRadiusEdge, std::sqrt(6.0) / 4.0, 1e-12);  // R/a of a regular tet
  EXPECT_EQ(q.invalidTets, 0);
  EXPECT_NEAR(q.perLabel.at(7).meshMm3, std::pow(2 * std::sqrt(2.0), 3) / (6 * std::sqrt(2.0)), 1e-12);
}

TEST(MeshQuality, RightCornerTetAndFlatAndInvertedTets) {
  Eigen::Matrix<double, 3, 4> P;
  P << 0, 1, 0, 0,
       0, 0, 1, 0,
       0, 0, 0, 1;
  TetMesh m = singleTet(P);
  MeshQuality q = measureQuality(m);
  EXPECT_NEAR(q.minDihedralDeg, 54.7356103172, 1e-8);  // between a face and the slanted face
  EXPECT_NEAR(q.maxDihedralDeg, 90.0, 1e-9);
  EXPECT_EQ(q.below10Deg, 0);
  std::swap(m.tets(2, 0), m.tets(3, 0));  // inverted
  EXPECT_EQ(measureQuality(m).invalidTets, 1);
  P(2, 3) = 1e-13;                        // flat
  EXPECT_EQ(measureQuality(singleTet(P)).invalidTets, 1);
  P(2, 3) = 0.05;                         // sliver-ish but valid: counted below 10°
  q = measureQuality(singleTet(P));
  EXPECT_EQ(q.invalidTets, 0);
  EXPECT_EQ(q.below10Deg, 1);
}
