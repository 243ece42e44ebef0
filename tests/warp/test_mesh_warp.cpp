// meshResamplingField against closed forms: identity, translation, affine maps (whose
// piecewise-linear inverse is exact), oblique grids, inverted tets.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "fem/box_mesh.h"
#include "warp/mesh_warp.h"
#include "warp_test_util.h"

using namespace brainshift;
using brainshift::test::obliqueGrid;
using brainshift::test::voxelPoint;

namespace {

// Box [0,20]³, 8 cells per side, jittered interior nodes (so tets are irregular).
TetMesh testBox() {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = 8;
  o.size = Eigen::Vector3d::Constant(20.0);
  o.jitter = 0.15;
  return boxMesh(o);
}

bool strictlyInsideBox(const Eigen::Vector3d& X, double lo, double hi, double margin) {
  return (X.array() > lo + margin).all() && (X.array() < hi - margin).all();
}
bool outsideBox(const Eigen::Vector3d& X, double lo, double hi, double margin) {
  return (X.array() < lo - margin).any() || (X.array() > hi + margin).any();
}

// Checks the field of the affine map φ(X) = A X + b over the box [0,20]³ on `grid`:
// d(x) = A⁻¹(x − b) − x wherever φ⁻¹(x) is inside the box, 0 wherever it is outside.
void checkAffine(const Eigen::Matrix3d& A, const Eigen::Vector3d& b, const ImageGeometry& grid, double tolMm) {
  const TetMesh mesh = testBox();
  const Eigen::Matrix3Xd u = ((A - Eigen::Matrix3d::Identity()) * mesh.X).colwise() + b;
  MeshWarpReport rep;
  const DisplacementImage f = meshResamplingField(mesh, u, grid, {}, &rep);
  ASSERT_EQ(f.data.size(), grid.voxelCount());
  EXPECT_EQ(rep.invertedTets, 0);
  EXPECT_EQ(rep.insideVoxels + rep.outsideVoxels, grid.voxelCount());
  const Eigen::Matrix3d Ainv = A.inverse();
  std::size_t inside = 0, checkedInside = 0, checkedOutside = 0;
  double maxErr = 0;
  for (int k = 0; k < grid.size[2]; ++k)
    for (int j = 0; j < grid.size[1]; ++j)
      for (int i = 0; i < grid.size[0]; ++i) {
        const Eigen::Vector3d x = voxelPoint(grid, i, j, k);
        const Eigen::Vector3d X = Ainv * (x - b);
        const Eigen::Vector3d d = f.data[grid.linear(i, j, k)].cast<double>();
        if (strictlyInsideBox(X, 0, 20, 1e-6)) {
          ++inside;
          ++checkedInside;
          maxErr = std::max(maxErr, (d - (X - x)).norm());
        } else if (outsideBox(X, 0, 20, 1e-6)) {
          ++checkedOutside;
          EXPECT_EQ(d.norm(), 0.0) << "voxel " << i << "," << j << "," << k << " outside the deformed mesh";
        } else if (d.norm() != 0.0) {
          ++inside;  // on the boundary (within 1e-6 mm): either answer is right
        }
      }
  EXPECT_GT(checkedInside, 1000u);
  EXPECT_GT(checkedOutside, 1000u);
  EXPECT_LT(maxErr, tolMm);
  EXPECT_EQ(rep.insideVoxels, inside);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", maxErr);
  ::testing::Test::RecordProperty("max_error_mm", buf);
}

}  // namespace

TEST(MeshResamplingField, IdentityGivesZeroField) {
  const TetMesh mesh = testBox();
  ImageGeometry g;
  g.size = {30, 28, 26};
  g.origin = Eigen::Vector3d(-3.1, -2.7, -2.3);
  g.spacing = Eigen::Vector3d(0.9, 1.0, 1.1);
  MeshWarpReport rep;
  const DisplacementImage f = meshResamplingField(mesh, Eigen::Matrix3Xd::Zero(3, mesh.nodeCount()), g, {}, &rep);
  double maxD = 0;
  std::size_t inside = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        maxD = std::max(maxD, static_cast<double>(f.data[g.linear(i, j, k)].norm()));
        if (strictlyInsideBox(voxelPoint(g, i, j, k), 0, 20, 1e-9)) ++inside;
      }
  EXPECT_LT(maxD, 1e-6);
  EXPECT_EQ(rep.insideVoxels, inside);  // the voxel centres inside the box (none lies on its faces)
  EXPECT_EQ(rep.invertedTets, 0);
}

TEST(MeshResamplingField, TranslationGivesMinusT) {
  const TetMesh mesh = testBox();
  const Eigen::Vector3d t(2.3, -1.1, 0.7);
  ImageGeometry g;
  g.size = {60, 60, 60};
  g.origin = Eigen::Vector3d::Constant(-5.0);
  g.spacing = Eigen::Vector3d::Constant(0.5);
  MeshWarpReport rep;
  const Eigen::Matrix3Xd u = t.replicate(1, mesh.nodeCount());
  const DisplacementImage f = meshResamplingField(mesh, u, g, {}, &rep);
  double maxErr = 0;
  std::size_t inside = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const Eigen::Vector3d X = voxelPoint(g, i, j, k) - t;
        const Eigen::Vector3d d = f.data[g.linear(i, j, k)].cast<double>();
        if (strictlyInsideBox(X, 0, 20, 1e-6)) {
          ++inside;
          maxErr = std::max(maxErr, (d + t).norm());
        } else if (outsideBox(X, 0, 20, 1e-6)) {
          EXPECT_EQ(d.norm(), 0.0);
        }
      }
  EXPECT_LT(maxErr, 1e-6);
  EXPECT_EQ(rep.insideVoxels, inside);
}

TEST(MeshResamplingField, AffineMapInvertedExactly) {
  Eigen::Matrix3d A;
  A << 1.10, 0.05, -0.02,  //
      -0.04, 0.92, 0.06,   //
      0.03, -0.05, 1.04;
  ImageGeometry g;
  g.size = {48, 44, 46};
  g.origin = Eigen::Vector3d(-4.37, -3.91, -4.13);
  g.spacing = Eigen::Vector3d::Constant(0.61);
  checkAffine(A, Eigen::Vector3d(1.5, -0.7, 0.3), g, 2e-6);
}

TEST(MeshResamplingField, ObliqueAnisotropicGrid) {
  // Rigid rotation plus stretch: large deformation, still affine.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d A = R * Eigen::Vector3d(1.2, 0.9, 1.0).asDiagonal();
  const ImageGeometry g = obliqueGrid({40, 36, 30}, Eigen::Vector3d(-8.2, -3.3, -6.1), Eigen::Vector3d(0.8, 0.95, 1.3),
                                      Eigen::Vector3d(0.3, -1, 0.5), 27.0);
  checkAffine(A, Eigen::Vector3d(3.0, -2.0, 1.0), g, 2e-6);
}

TEST(MeshResamplingField, InvertedTetsCountedAndSkipped) {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = 4;
  o.size = Eigen::Vector3d::Constant(8.0);
  TetMesh mesh = boxMesh(o);
  Eigen::Matrix3Xd u = Eigen::Matrix3Xd::Zero(3, mesh.nodeCount());
  // Push the node nearest the centre 5 mm along +x: tets on the +x side fold over.
  int centre = 0;
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if ((mesh.X.col(n) - Eigen::Vector3d::Constant(4)).norm() < (mesh.X.col(centre) - Eigen::Vector3d::Constant(4)).norm())
      centre = n;
  u.col(centre) = Eigen::Vector3d(5, 0, 0);
  TetMesh deformed = mesh;
  deformed.X += u;
  int expected = 0;
  for (int t = 0; t < mesh.tetCount(); ++t) expected += tetVolume(deformed, t) <= 0 ? 1 : 0;
  ASSERT_GT(expected, 0);

  ImageGeometry g;
  g.size = {24, 24, 24};
  g.origin = Eigen::Vector3d::Constant(-1.83);
  g.spacing = Eigen::Vector3d::Constant(0.5);
  MeshWarpReport rep;
  const DisplacementImage f = meshResamplingField(mesh, u, g, {}, &rep);
  EXPECT_EQ(rep.invertedTets, expected);
  // Brute-force reference: the first tet with J > 0 (lowest id) whose deformed shape
  // contains the voxel centre, barycentrics solved in physical space. The valid deformed
  // tets overlap here, so this checks both the skipping and the ownership rule.
  std::size_t inside = 0, mismatches = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const Eigen::Vector3d x = voxelPoint(g, i, j, k);
        Eigen::Vector3d expectedD = Eigen::Vector3d::Zero();
        for (int t = 0; t < mesh.tetCount(); ++t) {
          if (tetVolume(deformed, t) <= 0) continue;
          Eigen::Matrix3d D;
          for (int a = 0; a < 3; ++a) D.col(a) = deformed.X.col(mesh.tets(a + 1, t)) - deformed.X.col(mesh.tets(0, t));
          const Eigen::Vector3d b = D.lu().solve(x - deformed.X.col(mesh.tets(0, t)));
          const Eigen::Vector4d lambda(1 - b.sum(), b[0], b[1], b[2]);
          if (lambda.minCoeff() < -1e-9) continue;
          for (int a = 0; a < 4; ++a) expectedD -= lambda[a] * u.col(mesh.tets(a, t));
          ++inside;
          break;
        }
        if ((f.data[g.linear(i, j, k)].cast<double>() - expectedD).norm() > 1e-5) ++mismatches;
      }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(rep.insideVoxels, inside);
}

TEST(MeshResamplingField, SameFieldForAnyThreadCount) {
  const TetMesh mesh = testBox();
  Eigen::Matrix3Xd u(3, mesh.nodeCount());
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    const Eigen::Vector3d X = mesh.X.col(n);
    u.col(n) = Eigen::Vector3d(std::sin(0.2 * X.y()), 0.5 * std::cos(0.15 * X.z()), 0.3 * std::sin(0.1 * X.x()));
  }
  ImageGeometry g;
  g.size = {44, 44, 44};
  g.origin = Eigen::Vector3d::Constant(-1.0);
  g.spacing = Eigen::Vector3d::Constant(0.5);  // voxel centres on shared faces: the lowest tet id owns them
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const DisplacementImage a = meshResamplingField(mesh, u, g);
  omp_set_num_threads(2);
  const DisplacementImage b = meshResamplingField(mesh, u, g);
  omp_set_num_threads(saved);
  ASSERT_EQ(a.data.size(), b.data.size());
  for (std::size_t v = 0; v < a.data.size(); ++v) ASSERT_EQ(a.data[v], b.data[v]) << "voxel " << v;
}

TEST(MeshResamplingField, WrongDisplacementSizeIsInputError) {
  const TetMesh mesh = testBox();
  ImageGeometry g;
  g.size = {4, 4, 4};
  EXPECT_THROW(meshResamplingField(mesh, Eigen::Matrix3Xd::Zero(3, 5), g), InputError);
}

// The modelling field of an affine map is the map's displacement itself, at every voxel of
// the undeformed box, and zero outside it; it and the resampling field are inverse maps.
TEST(MeshModelingField, AffineDisplacementExactInsideTheUndeformedMesh) {
  Eigen::Matrix3d A;
  A << 1.08, 0.04, -0.03,  //
      -0.05, 0.94, 0.07,   //
      0.02, -0.06, 1.05;
  const Eigen::Vector3d b(2.5, -1.25, 0.75);
  const TetMesh mesh = testBox();
  const Eigen::Matrix3Xd u = ((A - Eigen::Matrix3d::Identity()) * mesh.X).colwise() + b;
  const ImageGeometry grid = obliqueGrid({40, 38, 42}, Eigen::Vector3d(-3.1, -2.7, -4.2), Eigen::Vector3d(0.7, 0.65, 0.6),
                                         Eigen::Vector3d(0.3, 1, 0.2), 12.0);
  MeshWarpReport rep;
  const DisplacementImage m = meshModelingField(mesh, u, grid, &rep);
  const DisplacementImage r = meshResamplingField(mesh, u, grid);
  std::size_t inside = 0;
  double maxErr = 0;
  for (int k = 0; k < grid.size[2]; ++k)
    for (int j = 0; j < grid.size[1]; ++j)
      for (int i = 0; i < grid.size[0]; ++i) {
        const Eigen::Vector3d X = voxelPoint(grid, i, j, k);
        const Eigen::Vector3d d = m.data[grid.linear(i, j, k)].cast<double>();
        if (strictlyInsideBox(X, 0, 20, 1e-6)) {
          ++inside;
          maxErr = std::max(maxErr, (d - ((A - Eigen::Matrix3d::Identity()) * X + b)).norm());
        } else if (outsideBox(X, 0, 20, 1e-6)) {
          EXPECT_EQ(d.norm(), 0.0) << "voxel " << i << "," << j << "," << k << " outside the undeformed mesh";
        }
      }
  EXPECT_GT(inside, 5000u);
  EXPECT_LT(maxErr, 2e-5);
  EXPECT_EQ(rep.invertedTets, 0);
  // The two fields are inverse maps: a voxel X (inside the box, away from its faces) moves to
  // x = X + m(X), and the resampling field of the same mesh there, interpolated trilinearly
  // (exact for an affine map), brings x back to X.
  double roundTrip = 0;
  int checked = 0;
  for (int k = 2; k < grid.size[2] - 2; k += 3)
    for (int j = 2; j < grid.size[1] - 2; j += 3)
      for (int i = 2; i < grid.size[0] - 2; i += 3) {
        const Eigen::Vector3d X = voxelPoint(grid, i, j, k);
        if (!strictlyInsideBox(X, 0, 20, 2.0)) continue;
        const Eigen::Vector3d x = X + m.data[grid.linear(i, j, k)].cast<double>();
        const Eigen::Vector3d ijk = grid.physicalToIndex(x);
        const Eigen::Vector3i i0 = ijk.array().floor().cast<int>();
        if ((i0.array() < 0).any() || (i0.array() + 1 >= Eigen::Array3i(grid.size[0], grid.size[1], grid.size[2])).any()) continue;
        const Eigen::Vector3d f = ijk - i0.cast<double>();
        Eigen::Vector3d rx = Eigen::Vector3d::Zero();
        bool allInside = true;
        for (int c = 0; c < 8; ++c) {
          const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
          const Eigen::Vector3f& r8 = r.data[grid.linear(i0.x() + di, i0.y() + dj, i0.z() + dk)];
          allInside &= r8.norm() > 0;
          rx += (di ? f.x() : 1 - f.x()) * (dj ? f.y() : 1 - f.y()) * (dk ? f.z() : 1 - f.z()) * r8.cast<double>();
        }
        if (!allInside) continue;
        roundTrip = std::max(roundTrip, (x + rx - X).norm());
        ++checked;
      }
  EXPECT_GT(checked, 100);
  EXPECT_LT(roundTrip, 1e-4);
}
