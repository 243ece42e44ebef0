// The vacated gap: voxels the brain left resample from ε outside the preop outline, at the
// closest outline point along the outward direction (closed form on a box), and a mesh whose
// top sank shows the outside label there, in the field as in the warped labels.
#include <gtest/gtest.h>

#include "fem/box_mesh.h"
#include "mesh/rigid_surface_aabb.h"
#include "warp/mesh_warp.h"
#include "warp/resample.h"
#include "warp/vacated_gap.h"

using namespace brainshift;

namespace {

// Box [0,20]³, 4 cells per side.
TetMesh box() {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = 4;
  o.size = Eigen::Vector3d::Constant(20.0);
  return boxMesh(o);
}

}  // namespace

TEST(VacatedGap, GapVoxelsResampleFromJustOutsideTheClosestOutlinePoint) {
  ImageGeometry g;
  g.size = {5, 5, 5};
  g.origin = Eigen::Vector3d(8, 8, 16);  // voxels z = 16..20 above the box's centre
  DisplacementImage field;
  field.geometry = g;
  field.data.assign(g.voxelCount(), Eigen::Vector3f::Zero());
  std::vector<std::uint8_t> vacated(g.voxelCount(), 0);
  vacated[g.linear(2, 2, 1)] = 1;  // (10, 10, 17): 3 mm below the top face
  vacated[g.linear(0, 2, 3)] = 1;  // (8, 10, 19): 1 mm below it
  VacatedGapOptions o;
  o.beyondMm = 1.5;
  EXPECT_EQ(fillVacatedGap(field, vacated, exteriorSurface(box()), o), 2u);
  EXPECT_LT((field.data[g.linear(2, 2, 1)] - Eigen::Vector3f(0, 0, 4.5f)).norm(), 1e-5f);  // to (10, 10, 21.5)
  EXPECT_LT((field.data[g.linear(0, 2, 3)] - Eigen::Vector3f(0, 0, 2.5f)).norm(), 1e-5f);  // to (8, 10, 21.5)
  EXPECT_EQ(field.data[g.linear(2, 2, 2)].norm(), 0.0f);  // not vacated: untouched
}

TEST(VacatedGap, SunkenTopShowsTheOutsideLabelInFieldAndWarpAlike) {
  // The top 5 mm of the box sink by 4 mm: voxels z in (16, 20) leave the deformed mesh.
  const TetMesh mesh = box();
  Eigen::Matrix3Xd u = Eigen::Matrix3Xd::Zero(3, mesh.nodeCount());
  for (int n = 0; n < mesh.nodeCount(); ++n) u(2, n) = -4.0 * std::max(0.0, mesh.X(2, n) - 15.0) / 5.0;
  ImageGeometry g;
  g.size = {30, 30, 30};
  g.origin = Eigen::Vector3d::Constant(-4.5);
  LabelImage labels;  // 1 inside the box, 9 outside (fluid)
  labels.geometry = g;
  labels.data.assign(g.voxelCount(), 9);
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 30; ++i) {
        const Eigen::Vector3d x = g.indexToPhysical(Eigen::Vector3d(i, j, k));
        if ((x.array() > 0).all() && (x.array() < 20).all()) labels.data[g.linear(i, j, k)] = 1;
      }
  std::vector<std::uint8_t> now, before;
  DisplacementImage field = meshResamplingField(mesh, u, g, {}, nullptr, &now);
  meshResamplingField(mesh, Eigen::Matrix3Xd::Zero(3, mesh.nodeCount()), g, {}, nullptr, &before);
  std::vector<std::uint8_t> vacated(now.size());
  for (std::size_t v = 0; v < now.size(); ++v) vacated[v] = before[v] && !now[v];
  const std::size_t filled = fillVacatedGap(field, vacated, exteriorSurface(mesh));
  EXPECT_GT(filled, 400u);  // a slab of 20 × 20 voxels, up to 4 layers thick
  const LabelImage warped = resampleLabels(labels, field);
  std::size_t gapFluid = 0;
  for (std::size_t v = 0; v < vacated.size(); ++v)
    if (vacated[v]) gapFluid += warped.data[v] == 9;
  EXPECT_EQ(gapFluid, filled) << "a gap voxel shows brain (d = 0 would show it everywhere in the gap)";
}
