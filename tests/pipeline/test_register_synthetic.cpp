// Registration accuracy on the default synthetic case (DESIGN.md §6 accuracy anchors):
// the intraop half is made by a richer truth model (finer mesh, Ogden, skull contact,
// small rigid motion); registration sees only the exposed cortex and is compared with the
// truth it never read.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "image/image_io.h"
#include "intraop_case.h"
#include "intraop_presets.h"
#include "intraop_writer.h"
#include "mesh/mesh_io.h"
#include "phantom_writer.h"
#include "pipeline/register_job.h"
#include "warp/displacement_field_io.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {
// Volume-weighted centroid of the tets of `label` (exact COG of the FE map's image).
Eigen::Vector3d meshCog(const TetMesh& m, int label) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double v = 0;
  for (int t = 0; t < m.tetCount(); ++t) {
    if (m.labels[t] != label) continue;
    const double vt = tetVolume(m, t);
    Eigen::Vector3d ct = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) ct += m.X.col(m.tets(a, t)) / 4;
    c += vt * ct;
    v += vt;
  }
  return c / v;
}

// The phantom and its intraop half for `preset`, written to dir/case.
IntraopCase writeCase(const fs::path& dir, const std::string& preset) {
  fs::remove_all(dir);
  const PhantomOptions po;
  const PhantomCase preop = makePhantom(po);
  writePhantomCase(preop, po, dir / "case");
  IntraopCase intraop = makeIntraopCase(po, preop, intraopPreset(preset).intraop);
  writeIntraopCase(intraop, dir / "case");
  return intraop;
}

// Registration inputs of a written case: its exposed cortex as the only evidence.
RegistrationInputs caseInputs(const fs::path& dir) {
  RegistrationInputs in;
  in.preopImage = dir / "case/preop_t1.nrrd";
  in.preopLabels = dir / "case/preop_labels.nrrd";
  in.evidence.surface = dir / "case/exposed_cortex.vtp";
  in.intraopLabels = dir / "case/intraop_labels.nrrd";
  in.intraopImage = dir / "case/intraop_t1.nrrd";
  return in;
}
}  // namespace

TEST(RegisterSynthetic, DefaultCaseCentresOfGravityWithinHalfAMillimetreOfTheTruth) {
  const fs::path dir = fs::temp_directory_path() / "brainshift_register_synthetic";
  const IntraopCase intraop = writeCase(dir, "default");
  ASSERT_EQ(intraop.truth.solve.status, SolveStatus::Converged) << intraop.truth.solve.message;
  const RegistrationInputs in = caseInputs(dir);
  RegistrationOptions o;
  o.figures = false;
  const RegistrationOutcome r = runRegistration(in, o, dir / "register");
  ASSERT_TRUE(r.solve.converged()) << r.solve.message;

  // Centre-of-gravity shifts from the meshes (volume-weighted tet centroids: free of the
  // intraop field-of-view crop and of voxelisation), against the truth mesh's.
  const TetMesh before = readMeshVtu(dir / "register/mesh_preop.vtu");
  const TetMesh after = readMeshVtu(dir / "register/mesh_intraop.vtu");
  std::printf("  structure    predicted shift (LPS mm)      true shift          error\n");
  int compared = 0;
  for (const StructureCog& truth : intraop.cogs) {
    if (truth.label != kTumour && truth.label != kVentricles) continue;
    ++compared;
    const Eigen::Vector3d predicted = meshCog(after, truth.label) - meshCog(before, truth.label);
    const Eigen::Vector3d trueShift = truth.intraopMesh - truth.preopMesh;
    const Eigen::Vector3d e = predicted - trueShift;
    std::printf("  %-10s %6.2f %6.2f %6.2f   %6.2f %6.2f %6.2f   %6.2f %6.2f %6.2f\n", labelName(truth.label).c_str(),
                predicted.x(), predicted.y(), predicted.z(), trueShift.x(), trueShift.y(), trueShift.z(), e.x(), e.y(),
                e.z());
    EXPECT_LT(e.cwiseAbs().maxCoeff(), 0.5) << labelName(truth.label);
  }
  EXPECT_EQ(compared, 2);
  // Ventricles' 95 % Hausdorff distance of warped preop vs intraop labels.
  int ventricles = 0;
  for (const auto& s : r.report.structures)
    if (s.label == kVentricles) {
      ++ventricles;
      ASSERT_TRUE(s.hausdorff95Mm.has_value());
      std::printf("  ventricles HD95 %.2f mm, Dice %.3f\n", *s.hausdorff95Mm, s.dice.value_or(-1));
      EXPECT_LE(*s.hausdorff95Mm, 1.5);
    }
  EXPECT_EQ(ventricles, 1);
  // Mean displacement error inside the (intraop) brain, reported.
  const DisplacementImage est = readDisplacementField(dir / "register/displacement_field.nrrd");
  ASSERT_EQ(est.data.size(), intraop.field.data.size());
  double sum = 0, sumTrue = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < est.data.size(); ++k) {
    const Label l = intraop.labels.data[k];
    if (l < kParenchyma || l > kBrainstem) continue;
    sum += (est.data[k] - intraop.field.data[k]).norm();
    sumTrue += intraop.field.data[k].norm();
    ++n;
  }
  std::printf("  mean displacement error inside the brain %.3f mm (mean true displacement %.3f mm, %zu voxels)\n",
              sum / n, sumTrue / n, n);
  EXPECT_LT(sum / n, sumTrue / n);  // better than no registration at all

  // The intraop labelmap alone as evidence (its brain outline where it left the preop one):
  // the same accuracy target.
  RegistrationInputs inL = in;
  inL.evidence = {};
  inL.evidence.brainLabelmap = in.intraopLabels;
  const RegistrationOutcome rl = runRegistration(inL, o, dir / "register_labels");
  ASSERT_TRUE(rl.solve.converged()) << rl.solve.message;
  const TetMesh afterL = readMeshVtu(dir / "register_labels/mesh_intraop.vtu");
  std::printf("  labelmap evidence (%s):\n", rl.report.evidence.c_str());
  for (const StructureCog& truth : intraop.cogs) {
    if (truth.label != kTumour && truth.label != kVentricles) continue;
    const Eigen::Vector3d e =
        meshCog(afterL, truth.label) - meshCog(before, truth.label) - (truth.intraopMesh - truth.preopMesh);
    std::printf("  %-10s error %6.2f %6.2f %6.2f\n", labelName(truth.label).c_str(), e.x(), e.y(), e.z());
    EXPECT_LT(e.cwiseAbs().maxCoeff(), 0.5) << labelName(truth.label);
  }
}

// The large preset (~15 mm shift): the pipeline stays stable (converged, no inverted tet,
// finite field) and its errors are reported. Its COG accuracy is printed, and bounded only
// loosely (half the true tumour shift), as the issue asks for stability here, not a target.
TEST(RegisterSynthetic, LargePresetStaysStableAndReportsItsErrors) {
  const fs::path dir = fs::temp_directory_path() / "brainshift_register_synthetic_large";
  const IntraopCase intraop = writeCase(dir, "large");
  ASSERT_EQ(intraop.truth.solve.status, SolveStatus::Converged) << intraop.truth.solve.message;
  const RegistrationInputs in = caseInputs(dir);
  RegistrationOptions o;
  o.figures = false;
  const RegistrationOutcome r = runRegistration(in, o, dir / "register");
  ASSERT_TRUE(r.solve.converged()) << r.solve.message;
  EXPECT_GT(r.solve.minJ, 0.0);
  const DisplacementImage est = readDisplacementField(dir / "register/displacement_field.nrrd");
  for (const auto& d : est.data) ASSERT_TRUE(d.allFinite());
  const TetMesh before = readMeshVtu(dir / "register/mesh_preop.vtu");
  const TetMesh after = readMeshVtu(dir / "register/mesh_intraop.vtu");
  std::printf("  large preset (%s; max |u| %.2f mm, min J %.3f):\n", r.report.evidence.c_str(),
              r.report.maxDisplacementMm, r.solve.minJ);
  for (const StructureCog& truth : intraop.cogs) {
    if (truth.label != kTumour && truth.label != kVentricles) continue;
    const Eigen::Vector3d trueShift = truth.intraopMesh - truth.preopMesh;
    const Eigen::Vector3d e = meshCog(after, truth.label) - meshCog(before, truth.label) - trueShift;
    std::printf("  %-10s true shift %6.2f %6.2f %6.2f   error %6.2f %6.2f %6.2f mm\n", labelName(truth.label).c_str(),
                trueShift.x(), trueShift.y(), trueShift.z(), e.x(), e.y(), e.z());
    if (truth.label == kTumour) {
      EXPECT_LT(e.norm(), 0.5 * trueShift.norm());
    }
  }
  for (const auto& s : r.report.structures)
    if (s.hausdorff95Mm) std::printf("  %-10s HD95 %.2f mm, Dice %.3f\n", s.name.c_str(), *s.hausdorff95Mm, s.dice.value_or(-1));
}
