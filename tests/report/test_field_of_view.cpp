// A structure the output grid cuts: its preop COG is that of the part in view, so that a pure
// translation reports exactly the translation however much of it is cropped.
#include <gtest/gtest.h>

#include "report/field_of_view.h"

using namespace brainshift;

TEST(FieldOfView, CroppedStructureUnderATranslationShiftsByTheTranslation) {
  // Preop: a 20 mm cube of label 1, corner at the origin, translated by s. The output grid
  // (1 mm voxels) sees only z < 8 of it; d = −s is the resampling field.
  const Eigen::Vector3d s(1.5, -2.0, 3.0);
  LabelImage warped;
  warped.geometry.size = {40, 40, 8};
  warped.geometry.origin = Eigen::Vector3d(-10, -10, 0.5);
  warped.data.assign(warped.geometry.voxelCount(), 0);
  DisplacementImage field;
  field.geometry = warped.geometry;
  field.data.assign(warped.geometry.voxelCount(), (-s).cast<float>());
  const ImageGeometry& g = warped.geometry;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const Eigen::Vector3d y = g.indexToPhysical(Eigen::Vector3d(i, j, k)), x = y - s;
        if ((x.array() >= 0).all() && (x.array() <= 20).all()) {
          warped.data[g.linear(i, j, k)] = 1;
          sum += y;
          ++n;
        }
      }
  ASSERT_GT(n, 0);
  StructureReport st;
  st.name = "cube";
  st.label = 1;
  st.preopCog = Eigen::Vector3d(10, 10, 10);  // the whole cube's
  st.predictedCog = sum / n;
  st.predictedShift = st.predictedCog - st.preopCog;
  st.observedCog = st.predictedCog + Eigen::Vector3d(0.25, 0, 0);
  // The deformed mesh only gives the structure's volume: one tet of label 1 holding the cube's 8000 mm³.
  TetMesh deformed;
  deformed.X.resize(3, 4);
  const double a = std::cbrt(6 * 8000.0);
  deformed.X << 0, a, 0, 0, 0, 0, a, 0, 0, 0, 0, a;
  deformed.tets.resize(4, 1);
  deformed.tets << 0, 1, 2, 3;
  deformed.labels = Eigen::VectorXi::Constant(1, 1);
  std::vector<StructureReport> structures{st};
  EXPECT_GT((structures[0].predictedShift - s).norm(), 1.0);  // the artefact: the whole cube's COG against the part's
  const auto notes = restrictToFieldOfView(structures, warped, field, deformed);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("cube: only"), std::string::npos) << notes[0];
  EXPECT_LT((structures[0].predictedShift - s).norm(), 1e-5) << structures[0].predictedShift.transpose();
  EXPECT_LT((*structures[0].shiftError - Eigen::Vector3d(-0.25, 0, 0)).norm(), 1e-5);

  // In full view nothing changes.
  std::vector<StructureReport> whole{st};
  deformed.X *= 0.5;  // 1/8 of the volume: the visible part is more than 98 % of it
  EXPECT_TRUE(restrictToFieldOfView(whole, warped, field, deformed).empty());
  EXPECT_EQ(whole[0].preopCog, st.preopCog);
}
