// resampleImage / resampleLabels: identity, whole-voxel translations, different and oblique
// moving/field grids (through physical coordinates), labels stay labels.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "core/error.h"
#include "warp/resample.h"
#include "warp_test_util.h"

using namespace brainshift;
using brainshift::test::obliqueGrid;
using brainshift::test::voxelPoint;

namespace {

ImageGeometry movingGrid() {
  return obliqueGrid({22, 19, 17}, Eigen::Vector3d(-12.5, 7.25, 3.0), Eigen::Vector3d(0.9, 1.1, 1.3),
                     Eigen::Vector3d(1, -0.5, 0.25), 23.0);
}

ScalarImage randomImage(const ImageGeometry& g, unsigned seed) {
  ScalarImage img;
  img.geometry = g;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.0f, 100.0f);
  img.data.resize(g.voxelCount());
  for (auto& v : img.data) v = U(rng);
  return img;
}

DisplacementImage constantField(const ImageGeometry& g, const Eigen::Vector3d& d) {
  DisplacementImage f;
  f.geometry = g;
  f.data.assign(g.voxelCount(), d.cast<float>());
  return f;
}

void expectSameGeometry(const ImageGeometry& a, const ImageGeometry& b) {
  EXPECT_EQ(a.size, b.size);
  EXPECT_LT((a.origin - b.origin).norm(), 1e-12);
  EXPECT_LT((a.spacing - b.spacing).norm(), 1e-12);
  EXPECT_LT((a.direction - b.direction).norm(), 1e-12);
}

}  // namespace

TEST(ResampleImage, IdentityReturnsTheInput) {
  const ScalarImage img = randomImage(movingGrid(), 3);
  const DisplacementImage zero = constantField(img.geometry, Eigen::Vector3d::Zero());
  for (Interpolation interp : {Interpolation::Linear, Interpolation::BSpline}) {
    const ScalarImage out = resampleImage(img, zero, interp);
    expectSameGeometry(out.geometry, img.geometry);
    ASSERT_EQ(out.data.size(), img.data.size());
    float maxErr = 0;
    for (std::size_t v = 0; v < img.data.size(); ++v) maxErr = std::max(maxErr, std::abs(out.data[v] - img.data[v]));
    // B-spline interpolation passes through the samples (up to its recursive-filter round-off).
    EXPECT_LT(maxErr, interp == Interpolation::Linear ? 1e-4f : 2e-3f) << "interpolation " << int(interp);
  }
}

TEST(ResampleImage, WholeVoxelTranslationIsExact) {
  const ScalarImage img = randomImage(movingGrid(), 5);
  const ImageGeometry& g = img.geometry;
  const int s[3] = {2, -1, 3};
  // d is a whole number of voxels along the (oblique) grid axes, in physical LPS mm.
  const Eigen::Vector3d d = g.direction * g.spacing.cwiseProduct(Eigen::Vector3d(s[0], s[1], s[2]));
  const float fill = -7.0f;
  for (Interpolation interp : {Interpolation::Linear, Interpolation::BSpline}) {
    const ScalarImage out = resampleImage(img, constantField(g, d), interp, fill);
    int inside = 0;
    for (int k = 0; k < g.size[2]; ++k)
      for (int j = 0; j < g.size[1]; ++j)
        for (int i = 0; i < g.size[0]; ++i) {
          const int si = i + s[0], sj = j + s[1], sk = k + s[2];
          const float got = out.data[g.linear(i, j, k)];
          if (si >= 0 && sj >= 0 && sk >= 0 && si < g.size[0] && sj < g.size[1] && sk < g.size[2]) {
            ++inside;
            ASSERT_NEAR(got, img.data[g.linear(si, sj, sk)], interp == Interpolation::Linear ? 1e-4 : 2e-3)
                << i << "," << j << "," << k;
          } else {
            ASSERT_EQ(got, fill) << i << "," << j << "," << k;
          }
        }
    EXPECT_EQ(inside, (g.size[0] - 2) * (g.size[1] - 1) * (g.size[2] - 3));
  }
}

TEST(ResampleImage, DifferentObliqueGridsThroughPhysicalPoints) {
  // Moving image sampling the affine function f(p) = c + a·p (trilinear interpolation
  // reproduces it exactly); field on another oblique grid with a non-uniform d(x).
  const ImageGeometry gm = obliqueGrid({40, 40, 40}, Eigen::Vector3d(-20, -18, -22), Eigen::Vector3d::Constant(1.1),
                                       Eigen::Vector3d(0, 0, 1), 20.0);
  const Eigen::Vector3d a(0.3, -0.2, 0.1);
  const double c = 50;
  ScalarImage moving;
  moving.geometry = gm;
  moving.data.resize(gm.voxelCount());
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i)
        moving.data[gm.linear(i, j, k)] = static_cast<float>(c + a.dot(voxelPoint(gm, i, j, k)));

  const ImageGeometry gf = obliqueGrid({20, 18, 16}, Eigen::Vector3d(-6, -4, -5), Eigen::Vector3d(1.0, 1.2, 0.9),
                                       Eigen::Vector3d(1, 0, 0), -15.0);
  DisplacementImage field;
  field.geometry = gf;
  field.data.resize(gf.voxelCount());
  for (int k = 0; k < gf.size[2]; ++k)
    for (int j = 0; j < gf.size[1]; ++j)
      for (int i = 0; i < gf.size[0]; ++i) {
        const Eigen::Vector3d x = voxelPoint(gf, i, j, k);
        field.data[gf.linear(i, j, k)] =
            Eigen::Vector3f(2.0f * std::sin(0.2 * x.y()), 1.5f * std::cos(0.1 * x.x()), 0.7f);
      }
  const float fill = -1.0f;
  const ScalarImage out = resampleImage(moving, field, Interpolation::Linear, fill);
  expectSameGeometry(out.geometry, gf);
  int checked = 0;
  for (int k = 0; k < gf.size[2]; ++k)
    for (int j = 0; j < gf.size[1]; ++j)
      for (int i = 0; i < gf.size[0]; ++i) {
        const Eigen::Vector3d p = voxelPoint(gf, i, j, k) + field.data[gf.linear(i, j, k)].cast<double>();
        const Eigen::Vector3d q = gm.physicalToIndex(p);
        if ((q.array() > 0.01).all() && (q.array() < 38.99).all()) {
          ++checked;
          ASSERT_NEAR(out.data[gf.linear(i, j, k)], c + a.dot(p), 1e-3) << i << "," << j << "," << k;
        }
      }
  EXPECT_GT(checked, static_cast<int>(gf.voxelCount() / 2));
  RecordProperty("checked_voxels", checked);
}

TEST(ResampleLabels, LabelsStayLabels) {
  const ImageGeometry g = movingGrid();
  LabelImage labels;
  labels.geometry = g;
  labels.data.resize(g.voxelCount());
  const Label values[3] = {1, 3, 7};
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) labels.data[g.linear(i, j, k)] = values[(i / 4 + j / 5 + k / 3) % 3];
  // A smooth, non-uniform field of a few voxels, on a different grid.
  const ImageGeometry gf = obliqueGrid({25, 21, 19}, g.origin, Eigen::Vector3d::Constant(0.8), Eigen::Vector3d(0, 1, 0), 10);
  DisplacementImage field;
  field.geometry = gf;
  field.data.resize(gf.voxelCount());
  for (int k = 0; k < gf.size[2]; ++k)
    for (int j = 0; j < gf.size[1]; ++j)
      for (int i = 0; i < gf.size[0]; ++i)
        field.data[gf.linear(i, j, k)] = Eigen::Vector3f(2.5f * std::sin(0.3f * j), -1.7f * std::cos(0.2f * k), 1.1f * i / 25);
  const LabelImage out = resampleLabels(labels, field);
  expectSameGeometry(out.geometry, gf);
  std::set<Label> seen(out.data.begin(), out.data.end());
  for (Label l : seen) EXPECT_TRUE(l == 0 || l == 1 || l == 3 || l == 7) << "label " << l;
  EXPECT_GE(seen.size(), 3u);  // a real mixture, not all background
}

TEST(ResampleLabels, WholeVoxelTranslationIsExact) {
  const ImageGeometry g = movingGrid();
  LabelImage labels;
  labels.geometry = g;
  labels.data.resize(g.voxelCount());
  for (std::size_t v = 0; v < labels.data.size(); ++v) labels.data[v] = static_cast<Label>(1 + v % 9);
  const Eigen::Vector3d d = g.direction * g.spacing.cwiseProduct(Eigen::Vector3d(-1, 2, 1));
  const LabelImage out = resampleLabels(labels, constantField(g, d));
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const int si = i - 1, sj = j + 2, sk = k + 1;
        const bool in = si >= 0 && sj < g.size[1] && sk < g.size[2];
        ASSERT_EQ(out.data[g.linear(i, j, k)], in ? labels.data[g.linear(si, sj, sk)] : Label{0});
      }
}

TEST(ResampleImage, InconsistentInputIsInputError) {
  ScalarImage img = randomImage(movingGrid(), 1);
  DisplacementImage f = constantField(img.geometry, Eigen::Vector3d::Zero());
  f.data.pop_back();
  EXPECT_THROW(resampleImage(img, f), InputError);
}
