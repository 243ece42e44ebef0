// The default phantom meshed at 3 mm (the demo's mesh), on the identity grid and on a grid
// tilted by 20°: the acceptance checks of the meshing stage.
#include <gtest/gtest.h>

#include "mesh/image_mesher.h"
#include "mesh/mesh_quality.h"
#include "mesh_test_util.h"
#include "phantom.h"

using namespace brainshift;

namespace {

// Smallest dihedral angle we accept, degrees. Perturbation and exudation aim at 7°;
// below 5° the element's stable explicit step (∝ smallest altitude) and the conditioning of
// the implicit tangent degrade sharply, so 5° is the documented floor.
constexpr double kMinDihedralDeg = 5.0;

struct Meshed {
  PhantomCase phantom;
  TetMesh mesh;
  MeshQuality quality;
};

Meshed meshPhantom(double tiltDeg) {
  PhantomOptions po;
  po.tiltDeg = tiltDeg;
  Meshed m{makePhantom(po), {}, {}};
  ImageMeshOptions o;
  o.sizeMm = 3.0;
  o.labels = {kParenchyma, kVentricles, kTumour, kBrainstem};
  m.mesh = meshLabelImage(m.phantom.labels, o);
  m.quality = measureQuality(m.mesh, &m.phantom.labels);
  return m;
}

const Meshed& identity() {
  static const Meshed m = meshPhantom(0.0);
  return m;
}
const Meshed& tilted() {
  static const Meshed m = meshPhantom(20.0);
  return m;
}


void expectAcceptable(const Meshed& m) {
  const MeshQuality& q = m.quality;
  EXPECT_EQ(q.invalidTets, 0);
  for (int t = 0; t < m.mesh.tetCount(); ++t) ASSERT_GT(tetVolume(m.mesh, t), 0) << "tet " << t;
  for (int l : {kParenchyma, kVentricles, kTumour, kBrainstem}) {
    ASSERT_TRUE(q.perLabel.count(l)) << "label " << l << " missing from the mesh";
    const auto& lv = q.perLabel.at(l);
    EXPECT_NEAR(lv.meshMm3 / lv.voxelMm3, 1.0, 0.03) << "label " << l;
  }
  EXPECT_EQ(q.perLabel.size(), 4u) << "CSF/skull must not be meshed";
  EXPECT_GT(q.minDihedralDeg, kMinDihedralDeg) << "worst tet " << q.worstTet;
  // Facets separate brain/outside, brain/ventricle and brain/tumour.
  std::set<std::pair<int, int>> pairs;
  for (Eigen::Index f = 0; f < m.mesh.facets.cols(); ++f)
    pairs.insert({m.mesh.facetLabels(0, f), m.mesh.facetLabels(1, f)});
  EXPECT_TRUE(pairs.count({kParenchyma, 0}));
  EXPECT_TRUE(pairs.count({kParenchyma, kVentricles}));
  EXPECT_TRUE(pairs.count({kParenchyma, kTumour}));
}

}  // namespace

TEST(PhantomMesh, Identity3mmMeetsVolumeAndQualityBounds) { expectAcceptable(identity()); }

TEST(PhantomMesh, Tilted3mmMeetsVolumeAndQualityBounds) {
  EXPECT_FALSE(tilted().phantom.labels.geometry.direction.isIdentity(1e-6));
  expectAcceptable(tilted());
}

TEST(PhantomMesh, TiltedGridMeshesInTheSamePhysicalPlace) {
  const PhantomOptions defaults;
  for (const Meshed* m : {&identity(), &tilted()})
    EXPECT_LT((test::labelCentroid(m->mesh, kTumour) - defaults.tumourCentre).norm(), 0.5)
        << test::labelCentroid(m->mesh, kTumour).transpose();
  for (int l : {kParenchyma, kVentricles})
    EXPECT_LT((test::labelCentroid(identity().mesh, l) - test::labelCentroid(tilted().mesh, l)).norm(), 0.5) << "label " << l;
  // The tumour is on the patient's right: x < 0 in LPS.
  EXPECT_LT(test::labelCentroid(tilted().mesh, kTumour).x(), 0.0);
}
