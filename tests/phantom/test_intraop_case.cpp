// The intraop half of a synthetic case on a coarse phantom (2 mm voxels, 5 mm truth mesh):
// truth solve converged, cortex sinks by the preset depth, the true field inverts the mesh
// map at the landmarks, COGs agree between mesh and labelmap, the degraded T1 has the
// requested grid and noise, the exposed cortex lies in the craniotomy, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "intraop_case.h"
#include "intraop_presets.h"

namespace brainshift {
namespace {

PhantomOptions coarsePhantom() {
  PhantomOptions o;
  o.spacing = 2.0;
  return o;
}

IntraopOptions coarseIntraop(const std::string& preset) {
  IntraopOptions o = intraopPreset(preset).intraop;
  o.model.meshSizeMm = 5.0;
  o.model.toleranceMm = 0.005;
  return o;
}

// Trilinear interpolation of a vector image at an LPS point (clamped inside the grid).
Eigen::Vector3d interpolate(const DisplacementImage& f, const Eigen::Vector3d& x) {
  const auto& g = f.geometry;
  const Eigen::Vector3d c = g.physicalToIndex(x);
  std::array<int, 3> i0;
  Eigen::Vector3d w;
  for (int a = 0; a < 3; ++a) {
    i0[a] = std::clamp(static_cast<int>(std::floor(c[a])), 0, g.size[a] - 2);
    w[a] = c[a] - i0[a];
  }
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const double wt = (dx ? w[0] : 1 - w[0]) * (dy ? w[1] : 1 - w[1]) * (dz ? w[2] : 1 - w[2]);
        s += wt * f.data[g.linear(i0[0] + dx, i0[1] + dy, i0[2] + dz)].cast<double>();
      }
  return s;
}

class IntraopCaseTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    preopOptions = new PhantomOptions(coarsePhantom());
    preop = new PhantomCase(makePhantom(*preopOptions));
    IntraopOptions o = coarseIntraop("default");
    o.rigid = RigidMotion{};  // so the cortex displacement is exactly the bump
    result = new IntraopCase(makeIntraopCase(*preopOptions, *preop, o));
  }
  static void TearDownTestSuite() {
    delete result;
    delete preop;
    delete preopOptions;
  }
  static PhantomOptions* preopOptions;
  static PhantomCase* preop;
  static IntraopCase* result;
};
PhantomOptions* IntraopCaseTest::preopOptions = nullptr;
PhantomCase* IntraopCaseTest::preop = nullptr;
IntraopCase* IntraopCaseTest::result = nullptr;

// One test body: gtest_discover_tests runs each TEST in its own process, and the case takes
// seconds to build, so every invariant is checked on one generation.
TEST_F(IntraopCaseTest, TruthImagesAndGroundTruthAreConsistent) {
  const IntraopCase& c = *result;
  const TruthSolution& t = c.truth;
  const double depth = c.options.craniotomy.depthMm, r = c.options.craniotomy.radiusMm;

  // Truth solve converged, no inverted element, the warp skipped no tet.
  ASSERT_TRUE(t.solve.converged()) << t.solve.message;
  EXPECT_GT(t.solve.minJ, 0.3);
  EXPECT_EQ(c.warpInvertedTets, 0);
  EXPECT_GT(t.contactNodes.size(), t.cortexNodes.size());

  // Max cortical displacement = the preset depth (the node nearest the axis has ρ < h/2,
  // so cos² ≥ 0.98 for h = 5 mm, r = 30 mm), and no node moves further than the cortex.
  double maxCortex = 0, maxAll = 0;
  for (int v : t.cortexNodes) maxCortex = std::max(maxCortex, t.u.col(v).norm());
  for (int v = 0; v < t.mesh.nodeCount(); ++v) maxAll = std::max(maxAll, t.u.col(v).norm());
  EXPECT_LE(maxCortex, depth + 1e-9);
  EXPECT_GE(maxCortex, 0.97 * depth);
  EXPECT_LE(maxAll, depth * 1.02);

  // Nearly incompressible brain: parenchyma keeps its volume within 1.5 %; the soft,
  // compressible ventricles take up volume lost under the craniotomy (they shrink).
  for (const auto& s : c.cogs) {
    if (s.label == kParenchyma || s.label == kTumour) {
      EXPECT_NEAR(s.intraopVolumeMm3 / s.preopVolumeMm3, 1.0, 0.015) << labelName(s.label);
    }
    if (s.label == kVentricles) {
      EXPECT_LT(s.intraopVolumeMm3, s.preopVolumeMm3);
    }
  }

  // Landmarks: x + d(x) = X at the intraop position (trilinear interpolation of the
  // written field), and X, x are the pair the FE map gives.
  ASSERT_EQ(static_cast<int>(c.landmarks.size()), c.options.landmarkCount);
  for (const auto& l : c.landmarks) {
    const Eigen::Vector3d back = l.intraop + interpolate(c.field, l.intraop);
    EXPECT_LT((back - l.preop).norm(), 0.1) << l.label << " moved " << (l.intraop - l.preop).norm() << " mm";
  }

  // COG: labelmap vs mesh, tumour and ventricles (inside the FOV), as shifts and absolute.
  // The tumour sphere is resolved by the coarse 5 mm test mesh; the thin ventricles are not
  // (voxels labelled ventricle in parenchyma tets do not shrink with the soft ventricle
  // tets), hence their looser bound here (the default 3 mm case is reported in the issue).
  for (const auto& s : c.cogs) {
    if (s.label != kTumour && s.label != kVentricles) continue;
    const double tol = s.label == kTumour ? 0.5 : 1.5;
    EXPECT_GT(s.intraopImageFraction, 0.8) << labelName(s.label);
    const Eigen::Vector3d meshShift = s.intraopMesh - s.preopMesh, imageShift = s.intraopImage - s.preopImage;
    EXPECT_LT((imageShift - meshShift).norm(), tol) << labelName(s.label) << " mesh shift " << meshShift.transpose()
                                                     << " labelmap shift " << imageShift.transpose();
    EXPECT_LT((s.intraopImage - s.intraopMesh).norm(), 2 * tol) << labelName(s.label);
  }

  // Degraded T1: requested slice spacing, in-plane preop spacing, FOV, noise σ in air.
  const auto& g = c.t1.geometry;
  const auto& im = c.options.imaging;
  EXPECT_DOUBLE_EQ(g.spacing[im.sliceAxis], im.sliceSpacingMm);
  for (int a = 0; a < 3; ++a) {
    if (a != im.sliceAxis) {
      EXPECT_DOUBLE_EQ(g.spacing[a], preop->t1.geometry.spacing[a]);
    }
    EXPECT_LE((g.size[a] - 1) * g.spacing[a], im.fovMm[a] + 1e-9);
  }
  EXPECT_LT(g.voxelCount() * g.voxelVolume(), 0.8 * preop->t1.geometry.voxelCount() * preop->t1.geometry.voxelVolume());
  EXPECT_EQ(c.labels.geometry.size, g.size);
  EXPECT_EQ(c.field.geometry.size, g.size);
  double s1 = 0, s2 = 0;
  std::size_t n = 0, air = 0, brain = 0;
  for (std::size_t v = 0; v < c.t1.data.size(); ++v) {
    if (c.labels.data[v] == 0) {
      s1 += c.t1.data[v];
      s2 += double(c.t1.data[v]) * c.t1.data[v];
      ++n;
    }
    if (c.labels.data[v] >= 1 && c.labels.data[v] <= 4) ++brain;
  }
  ASSERT_GT(n, 1000u);
  const double mean = s1 / n, sd = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(sd, im.noiseSigma, 0.1 * im.noiseSigma);  // label 0 is clean-black air: only the added noise
  EXPECT_GT(brain, 0u);

  // The opened cavity: air (label 0) where the cortex sank, inside the craniotomy.
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const Eigen::Vector3d d = g.indexToPhysical(Eigen::Vector3d(i, j, k)) - t.centre;
        const double axial = d.dot(t.axis), rho = (d - axial * t.axis).norm();
        if (rho < 5 && axial < -1 && axial > -0.6 * depth) {
          ++air;
          EXPECT_EQ(c.labels.data[g.linear(i, j, k)], 0) << "at axial " << axial << " mm";
        }
      }
  EXPECT_GT(air, 0u);

  // Exposed cortex: inside the craniotomy radius, deformed (sunk below the preop centre).
  ASSERT_GT(c.exposedCortex.F.cols(), 10);
  for (Eigen::Index v = 0; v < c.exposedCortex.V.cols(); ++v) {
    const Eigen::Vector3d d = c.exposedCortex.V.col(v) - t.centre;
    const double axial = d.dot(t.axis);
    EXPECT_LT((d - axial * t.axis).norm(), r + 1e-9);
  }
  double deepest = 0;
  for (Eigen::Index v = 0; v < c.exposedCortex.V.cols(); ++v)
    deepest = std::min(deepest, (c.exposedCortex.V.col(v) - t.centre).dot(t.axis));
  EXPECT_LT(deepest, -0.9 * depth);
}

TEST(IntraopCase, DeterministicForASeed) {
  PhantomOptions po = coarsePhantom();
  po.spacing = 3.0;
  const PhantomCase p = makePhantom(po);
  IntraopOptions o = coarseIntraop("small");
  o.model.meshSizeMm = 8.0;
  o.model.toleranceMm = 0.02;  // skull contact kept: without it the brain is floppy and DR slow
  const IntraopCase a = makeIntraopCase(po, p, o), b = makeIntraopCase(po, p, o);
  ASSERT_EQ(a.truth.u.cols(), b.truth.u.cols());
  EXPECT_EQ((a.truth.u - b.truth.u).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.t1.data, b.t1.data);
  EXPECT_EQ(a.labels.data, b.labels.data);
  ASSERT_EQ(a.landmarks.size(), b.landmarks.size());
  for (std::size_t k = 0; k < a.landmarks.size(); ++k) EXPECT_EQ(a.landmarks[k].intraop, b.landmarks[k].intraop);
}

}  // namespace
}  // namespace brainshift
