// Mesh field → ITK resampling end to end: the identity warp returns the image, a rigid
// whole-voxel translation of the mesh shifts the image by whole voxels inside it.
#include <gtest/gtest.h>

#include <random>

#include "fem/box_mesh.h"
#include "warp/mesh_warp.h"
#include "warp/resample.h"

using namespace brainshift;

namespace {

ScalarImage randomImage(const ImageGeometry& g) {
  ScalarImage img;
  img.geometry = g;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> U(0.0f, 100.0f);
  img.data.resize(g.voxelCount());
  for (auto& v : img.data) v = U(rng);
  return img;
}

TetMesh box() {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = 5;
  o.size = Eigen::Vector3d::Constant(15.0);
  o.origin = Eigen::Vector3d::Constant(5.0);
  o.jitter = 0.1;
  return boxMesh(o);
}

ImageGeometry grid() {
  ImageGeometry g;
  g.size = {28, 27, 26};
  g.origin = Eigen::Vector3d(0.25, 0.5, 0.75);  // no voxel centre on a face of the box
  return g;
}

}  // namespace

TEST(WarpPipeline, IdentityWarpReturnsTheImage) {
  const TetMesh mesh = box();
  const ScalarImage img = randomImage(grid());
  MeshWarpReport rep;
  const DisplacementImage f = meshResamplingField(mesh, Eigen::Matrix3Xd::Zero(3, mesh.nodeCount()), img.geometry, {}, &rep);
  EXPECT_EQ(rep.insideVoxels, 15u * 15u * 15u);
  const ScalarImage out = resampleImage(img, f);
  for (std::size_t v = 0; v < img.data.size(); ++v) ASSERT_NEAR(out.data[v], img.data[v], 1e-4) << v;
}

TEST(WarpPipeline, WholeVoxelMeshTranslationShiftsTheImage) {
  const TetMesh mesh = box();
  const ScalarImage img = randomImage(grid());
  const ImageGeometry& g = img.geometry;
  const int s[3] = {2, -1, 3};
  const Eigen::Vector3d t(s[0], s[1], s[2]);  // 1 mm voxels
  const DisplacementImage f = meshResamplingField(mesh, t.replicate(1, mesh.nodeCount()), g);
  const ScalarImage out = resampleImage(img, f);
  int moved = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const Eigen::Vector3d X = g.indexToPhysical(Eigen::Vector3d(i, j, k)) - t;  // preimage
        const bool inBox = (X.array() > 5).all() && (X.array() < 20).all();
        const std::size_t src = inBox ? g.linear(i - s[0], j - s[1], k - s[2]) : g.linear(i, j, k);
        ASSERT_NEAR(out.data[g.linear(i, j, k)], img.data[src], 1e-4) << i << "," << j << "," << k;
        moved += inBox;
      }
  EXPECT_EQ(moved, 15 * 15 * 15);
}
