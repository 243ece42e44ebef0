// case_metrics on a small hand-built case: a constant true shift, a prediction equal to the
// truth (every error 0) and one off by a constant voxel-exact offset c (COG errors −c, field
// errors |c|, TRE |c|), and a field on the wrong grid (refused); structures found by name.
#include "case_metrics.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/error.h"
#include "image/image_io.h"
#include "report/markups_io.h"
#include "warp/displacement_field_io.h"
#include "warp/resample.h"

namespace brainshift::bench {
namespace {

namespace fs = std::filesystem;

DisplacementImage constantField(const ImageGeometry& g, const Eigen::Vector3f& d) {
  DisplacementImage f;
  f.geometry = g;
  f.data.assign(g.voxelCount(), d);
  return f;
}

// Preop 40³ at 1 mm: parenchyma ball r 15 holding ventricles (r 4) and tumour (r 5). Intraop
// grid: 1 × 1 × 2 mm slices, cropped but holding every structure. True field d = (2, 0, 0) mm.
class CaseMetricsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("brainshift_test_case_metrics_" + std::to_string(getpid()));
    fs::create_directories(dir / "truth");
    LabelImage pre;
    pre.geometry.size = {40, 40, 40};
    pre.data.assign(pre.geometry.voxelCount(), 0);
    const Eigen::Vector3d c(20, 20, 20), vent(14, 20, 20), tum(26, 21, 19);
    for (int k = 0; k < 40; ++k)
      for (int j = 0; j < 40; ++j)
        for (int i = 0; i < 40; ++i) {
          const Eigen::Vector3d x(i, j, k);
          Label l = (x - c).norm() < 15 ? 1 : 0;
          if ((x - vent).norm() < 4) l = 2;
          if ((x - tum).norm() < 5) l = 3;
          pre.data[pre.geometry.linear(i, j, k)] = l;
        }
    grid.size = {36, 36, 18};
    grid.origin = Eigen::Vector3d(2, 2, 2);
    grid.spacing = Eigen::Vector3d(1, 1, 2);
    trueField = constantField(grid, Eigen::Vector3f(2, 0, 0));
    writeLabelImage(pre, dir / "preop_labels.nrrd");
    writeLabelImage(resampleLabels(pre, trueField), dir / "intraop_labels.nrrd");
    writeDisplacementFieldNrrd(trueField, dir / "truth" / "displacement_field.nrrd");
    // x + d(x) = p: a preop landmark p is at p − d intraop.
    PointList p{"preop", {}}, q{"intraop", {}};
    for (const Eigen::Vector3d& x : {Eigen::Vector3d(20, 20, 20), Eigen::Vector3d(15.5, 22.25, 18), Eigen::Vector3d(27, 14, 25)}) {
      p.points.push_back({"L" + std::to_string(p.points.size()), x, ""});
      q.points.push_back({"L" + std::to_string(q.points.size()), x - Eigen::Vector3d(2, 0, 0), ""});
    }
    writeMarkupsJson(p, dir / "truth" / "preop_landmarks.mrk.json");
    writeMarkupsJson(q, dir / "truth" / "intraop_landmarks.mrk.json");
    truth = loadCaseTruth(dir);
  }
  void TearDown() override { fs::remove_all(dir); }

  fs::path dir;
  ImageGeometry grid;
  DisplacementImage trueField;
  CaseTruth truth;
};

TEST_F(CaseMetricsTest, TruthScoredAgainstItselfHasNoError) {
  const CaseMetrics m = scoreField(truth, trueField, "truth");
  ASSERT_EQ(m.structures.size(), 3u);
  for (const StructureMetrics& s : m.structures) {
    SCOPED_TRACE(s.name);
    // The structure moved by −d on the intraop grid, and the prediction recovers it exactly.
    EXPECT_NEAR((s.trueShift - Eigen::Vector3d(-2, 0, 0)).norm(), 0.0, 1e-9);
    EXPECT_NEAR(s.cogErrorVsTruthMm, 0.0, 1e-9);
    EXPECT_NEAR(s.cogErrorVsObservedMm, 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(s.dice, 1.0);
    EXPECT_DOUBLE_EQ(s.hausdorff95Mm, 0.0);
  }
  EXPECT_GT(m.brainVoxels, 1000u);
  EXPECT_EQ(m.vacatedVoxels, 0u);
  EXPECT_DOUBLE_EQ(m.fieldErrorMeanMm, 0.0);
  EXPECT_DOUBLE_EQ(m.fieldErrorP95Mm, 0.0);
  EXPECT_NEAR(m.trueDisplacementMeanMm, 2.0, 1e-6);
  EXPECT_EQ(m.tre.count, 3u);
  EXPECT_NEAR(m.tre.maxMm, 0.0, 1e-3);
  EXPECT_NEAR(m.tre.maxShiftMm, 2.0, 1e-9);
}

TEST_F(CaseMetricsTest, ConstantOffsetGivesThatOffsetBackInEveryError) {
  // d + c with c one voxel along y: every warped structure sits at −c from the truth's.
  const Eigen::Vector3f c(0, 1, 0);
  const CaseMetrics m = scoreField(truth, constantField(grid, trueField.data[0] + c), "offset");
  for (const StructureMetrics& s : m.structures) {
    SCOPED_TRACE(s.name);
    EXPECT_NEAR((s.cogErrorVsTruth - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-9);
    EXPECT_NEAR(s.cogErrorVsTruthMm, 1.0, 1e-9);
    EXPECT_LT(s.dice, 1.0);
    EXPECT_NEAR(s.hausdorff95Mm, 1.0, 1e-9);
  }
  EXPECT_NEAR(m.fieldErrorMeanMm, 1.0, 1e-6);
  EXPECT_NEAR(m.fieldErrorP95Mm, 1.0, 1e-6);
  EXPECT_NEAR(m.tre.meanMm, 1.0, 1e-3);
}

TEST_F(CaseMetricsTest, FindStructureByName) {
  const CaseMetrics m = scoreField(truth, trueField, "truth");
  const StructureMetrics* v = findStructure(m, "ventricles");
  ASSERT_NE(v, nullptr);
  EXPECT_EQ(v->label, 2);
  EXPECT_EQ(findStructure(m, "skull"), nullptr);
}

TEST_F(CaseMetricsTest, FieldOnAnotherGridIsRefused) {
  ImageGeometry other = grid;
  other.spacing.z() = 1.0;
  EXPECT_THROW(scoreField(truth, constantField(other, Eigen::Vector3f::Zero()), "wrong grid"), InputError);
}

}  // namespace
}  // namespace brainshift::bench
