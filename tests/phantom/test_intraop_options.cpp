// Intraop presets and options: validation naming the option, the rigid motion, the intraop grid.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "intraop_case.h"
#include "intraop_presets.h"
#include "intraop_truth.h"
#include "phantom.h"

namespace brainshift {
namespace {

// Runs f, expects an InputError whose message contains `needle`.
template <class F>
void expectInputError(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected one naming " << needle << ")";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(IntraopPresets, EveryNamedPresetIsValidAndOrderedByDepth) {
  for (const auto& name : intraopPresetNames()) {
    const IntraopPreset p = intraopPreset(name);
    EXPECT_EQ(p.intraop.preset, name);
    EXPECT_NO_THROW(validateIntraopOptions(p.intraop)) << name;
    // Default rigid motion is small: ≤ 0.5 mm and ≤ 0.5°.
    EXPECT_LE(p.intraop.rigid.translationMm.norm(), 0.5 + 1e-12) << name;
    EXPECT_LE(p.intraop.rigid.rotationDeg.norm(), 0.5 + 1e-12) << name;
  }
  EXPECT_NEAR(intraopPreset("small").intraop.craniotomy.depthMm, 5.0, 1e-12);
  EXPECT_NEAR(intraopPreset("default").intraop.craniotomy.depthMm, 8.0, 1e-12);
  EXPECT_NEAR(intraopPreset("large").intraop.craniotomy.depthMm, 15.0, 1e-12);
  EXPECT_TRUE(intraopPreset("near").placesTumour);
  EXPECT_TRUE(intraopPreset("deep").placesTumour);
}

TEST(IntraopPresets, NearAndDeepTumoursAreValidPhantomsAtTheirDistances) {
  const Eigen::Vector3d axis = intraopPreset("default").intraop.craniotomy.direction.normalized();
  for (const char* name : {"near", "deep"}) {
    const IntraopPreset p = intraopPreset(name);
    PhantomOptions o;
    o.spacing = 3.0;
    o.tumourCentre = p.tumourCentre;
    o.tumourDiameter = p.tumourDiameter;
    EXPECT_NO_THROW(makePhantom(o)) << name;  // the tumour fits in the parenchyma
  }
  // Radial distance of the tumour centre from the craniotomy axis: near is on it, deep is not,
  // and deep is much closer to the brain centre along the axis.
  auto radial = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3d d = x - kPhantomBrainCentre;
    return (d - d.dot(axis) * axis).norm();
  };
  EXPECT_LT(radial(intraopPreset("near").tumourCentre), 1e-9);
  EXPECT_GT(radial(intraopPreset("deep").tumourCentre), 15.0);
  EXPECT_LT((intraopPreset("deep").tumourCentre - kPhantomBrainCentre).dot(axis),
            (intraopPreset("near").tumourCentre - kPhantomBrainCentre).dot(axis) - 15.0);
}

TEST(IntraopPresets, UnknownPresetNamesTheOption) {
  expectInputError([] { intraopPreset("medium"); }, "preset");
  expectInputError([] { intraopPreset("medium"); }, "default");  // lists the valid names
}

TEST(IntraopOptions, BadValuesNameTheOption) {
  auto with = [](auto edit) {
    IntraopOptions o = intraopPreset("default").intraop;
    edit(o);
    return o;
  };
  const std::vector<std::pair<IntraopOptions, std::string>> cases = {
      {with([](IntraopOptions& o) { o.craniotomy.radiusMm = -1; }), "craniotomy.radiusMm"},
      {with([](IntraopOptions& o) { o.craniotomy.depthMm = NAN; }), "craniotomy.depthMm"},
      {with([](IntraopOptions& o) { o.craniotomy.direction.setZero(); }), "craniotomy.direction"},
      {with([](IntraopOptions& o) { o.rigid.rotationDeg.x() = 30; }), "rigid.rotationDeg"},
      {with([](IntraopOptions& o) { o.model.meshSizeMm = 0.1; }), "model.meshSizeMm"},
      {with([](IntraopOptions& o) { o.model.poisson = 0.5; }), "model.poisson"},
      {with([](IntraopOptions& o) { o.model.tumourE = 0; }), "model.tumourE"},
      {with([](IntraopOptions& o) { o.model.toleranceMm = 0; }), "model.toleranceMm"},
      {with([](IntraopOptions& o) { o.imaging.sliceAxis = 3; }), "imaging.sliceAxis"},
      {with([](IntraopOptions& o) { o.imaging.sliceSpacingMm = 0; }), "imaging.sliceSpacingMm"},
      {with([](IntraopOptions& o) { o.imaging.fovMm.y() = 5; }), "imaging.fovMm"},
      {with([](IntraopOptions& o) { o.imaging.noiseSigma = -1; }), "imaging.noiseSigma"},
      {with([](IntraopOptions& o) { o.landmarkCount = 0; }), "landmarkCount"},
  };
  for (const auto& [o, name] : cases) expectInputError([&] { validateIntraopOptions(o); }, "IntraopOptions." + name);
  // makeIntraopCase validates before any work.
  PhantomOptions po;
  po.spacing = 4.0;
  const PhantomCase p = makePhantom(po);
  expectInputError([&] { makeIntraopCase(po, p, cases[0].first); }, "craniotomy.radiusMm");
}

TEST(RigidMotion, RotationKeepsDistancesToTheCentreAndTranslationIsUniform) {
  Eigen::Matrix3Xd X(3, 3);
  X << 10, -40, 3, 20, 5, -60, -7, 33, 80;
  RigidMotion m;
  m.rotationDeg = Eigen::Vector3d(0, 0, 90);  // quarter turn about z through the brain centre
  const Eigen::Matrix3Xd u = rigidMotionDisplacement(m, X);
  for (int c = 0; c < 3; ++c) {
    const Eigen::Vector3d p = X.col(c) - kPhantomBrainCentre, q = X.col(c) + u.col(c) - kPhantomBrainCentre;
    EXPECT_NEAR(q.x(), -p.y(), 1e-12);  // (x, y) → (−y, x)
    EXPECT_NEAR(q.y(), p.x(), 1e-12);
    EXPECT_NEAR(q.z(), p.z(), 1e-12);
  }
  RigidMotion t;
  t.translationMm = Eigen::Vector3d(0.3, -0.2, 0.1);
  const Eigen::Matrix3Xd ut = rigidMotionDisplacement(t, X);
  for (int c = 0; c < 3; ++c) EXPECT_LT((ut.col(c) - t.translationMm).norm(), 1e-15);
}

TEST(IntraopGrid, SliceSpacingFieldOfViewAndCentre) {
  ImageGeometry pre;
  pre.size = {200, 220, 180};
  pre.spacing = Eigen::Vector3d(1.0, 1.0, 1.0);
  pre.origin = kPhantomBrainCentre - Eigen::Vector3d(100, 110, 90);
  IntraopImagingOptions im;
  im.sliceAxis = 1;
  im.sliceSpacingMm = 2.5;
  im.fovMm = Eigen::Vector3d(150, 160, 120);
  im.fovShiftMm = 10;
  const Eigen::Vector3d axis(0, 0, 1);
  const ImageGeometry g = intraopGrid(pre, im, axis);
  EXPECT_DOUBLE_EQ(g.spacing[1], 2.5);
  EXPECT_DOUBLE_EQ(g.spacing[0], 1.0);
  EXPECT_DOUBLE_EQ(g.spacing[2], 1.0);
  for (int m = 0; m < 3; ++m) {
    const double extent = (g.size[m] - 1) * g.spacing[m];
    EXPECT_LE(extent, im.fovMm[m] + 1e-9);
    EXPECT_GT(extent, im.fovMm[m] - g.spacing[m] - 1e-9);
  }
  const Eigen::Vector3d centre = g.indexToPhysical(0.5 * Eigen::Vector3d(g.size[0] - 1, g.size[1] - 1, g.size[2] - 1));
  EXPECT_LT((centre - (kPhantomBrainCentre + 10 * axis)).norm(), 1e-9);
  // A FOV larger than the preop grid is clipped to it.
  im.fovMm = Eigen::Vector3d(500, 500, 500);
  const ImageGeometry c = intraopGrid(pre, im, axis);
  for (int m = 0; m < 3; ++m) EXPECT_LE((c.size[m] - 1) * c.spacing[m], (pre.size[m] - 1) * pre.spacing[m] + 1e-9);
}

}  // namespace
}  // namespace brainshift
