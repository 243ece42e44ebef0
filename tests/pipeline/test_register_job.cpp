// The registration job end to end on the preop phantom: identity evidence gives the
// identity warp; bad evidence fails loudly and leaves nothing behind.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <tuple>
#include <fstream>
#include <unistd.h>

#include "core/error.h"
#include "core/node_selection.h"
#include "image/image_io.h"
#include "image/segmentation_io.h"
#include "mesh/image_mesher.h"
#include "mesh/mesh_io.h"
#include "phantom_writer.h"
#include "pipeline/intraop_evidence.h"
#include "pipeline/register_job.h"
#include "pipeline/registration_scene.h"
#include "pipeline/report_job.h"
#include "pipeline/warp_job.h"
#include "report/markups_io.h"
#include "warp/displacement_field_io.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {
// A 2 mm phantom case, written once per process (CTest runs the tests as parallel processes).
const fs::path& phantomCase() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("brainshift_register_job_test_" + std::to_string(::getpid()));
    fs::remove_all(d);
    PhantomOptions po;
    po.spacing = 2.0;
    writePhantomCase(makePhantom(po), po, d);
    return d;
  }();
  return dir;
}

RegistrationInputs inputs() {
  RegistrationInputs in;
  in.preopImage = phantomCase() / "preop_t1.nrrd";
  in.preopLabels = phantomCase() / "preop_labels.nrrd";
  return in;
}

RegistrationOptions coarse() {
  RegistrationOptions o;
  o.meshSizeMm = 8.0;
  return o;
}

bool onlyStagingFree(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(".staging", 0) == 0 ||
        e.path().filename().string().find(".partial") != std::string::npos)
      return false;
  return true;
}
// Tumour and ventricles both reported, each shifted by t (to 0.05 mm).
void expectInteriorShiftedBy(const RegistrationOutcome& r, const Eigen::Vector3d& t) {
  int checked = 0;
  for (const auto& s : r.report.structures)
    if (s.name == "tumour" || s.name == "ventricles") {
      ++checked;
      EXPECT_LT((s.predictedShift - t).cwiseAbs().maxCoeff(), 0.05) << s.name << ": " << s.predictedShift.transpose();
    }
  EXPECT_EQ(checked, 2);
}

// `id ux uy uz` lines giving every node in `ids` the displacement t.
void writeNodeFile(const fs::path& path, const std::vector<int>& ids, const Eigen::Vector3d& t) {
  std::ofstream f(path);
  for (int i : ids) f << i << " " << t.x() << " " << t.y() << " " << t.z() << "\n";
}
}  // namespace

TEST(RegisterJob, ZeroEvidenceGivesTheIdentityWarpAndEveryOutput) {
  const fs::path out = fs::temp_directory_path() / "brainshift_register_identity";
  fs::remove_all(out);
  const fs::path nodes = out.string() + "_nodes.txt";
  {
    std::ofstream f(nodes);
    for (int i = 0; i < 20; ++i) f << i << " 0 0 0\n";  // intraop = preop at 20 nodes
  }
  RegistrationInputs in = inputs();
  in.evidence.nodeDisplacements = nodes;
  in.intraopLabels = in.preopLabels;  // observed = preop: zero observed shift
  const RegistrationOutcome r = runRegistration(in, coarse(), out);
  ASSERT_TRUE(r.solve.converged()) << r.solve.message;

  const DisplacementImage field = readDisplacementField(out / "displacement_field.h5");
  double maxD = 0;
  for (const auto& d : field.data) maxD = std::max(maxD, static_cast<double>(d.norm()));
  EXPECT_LT(maxD, 1e-6);
  const ScalarImage preop = readScalarImage(in.preopImage), warped = readScalarImage(out / "warped_t1.nrrd");
  ASSERT_EQ(warped.data.size(), preop.data.size());
  double maxDiff = 0;
  for (std::size_t k = 0; k < preop.data.size(); ++k)
    maxDiff = std::max(maxDiff, static_cast<double>(std::abs(warped.data[k] - preop.data[k])));
  EXPECT_LT(maxDiff, 1e-3);
  const LabelImage labels = readLabelImage(in.preopLabels), warpedLabels = readLabelImage(out / "warped_labels.nrrd");
  EXPECT_EQ(warpedLabels.data, labels.data);
  for (const auto& s : r.report.structures) {
    EXPECT_LT(s.predictedShift.norm(), 1e-6) << s.name;
    ASSERT_TRUE(s.dice.has_value());
    EXPECT_DOUBLE_EQ(*s.dice, 1.0) << s.name;
  }
  for (const char* f : {"warped_t1.nrrd", "warped_labels.seg.nrrd", "displacement_field.nrrd", "mesh_preop.vtu",
                        "mesh_intraop.vtu", "report.json", "report.md", "solve.json", "cog_preop.mrk.json",
                        "cog_predicted.mrk.json", "figure_axial.png", "figure_coronal.png", "figure_displacement.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_EQ(readPointList(out / "cog_predicted.mrk.json").points.size(), r.report.structures.size());
  EXPECT_TRUE(onlyStagingFree(out));
}

TEST(RegisterJob, WholeVoxelTranslationMovesTumourAndVentriclesExactly) {
  // Every node moved by t = a whole number of voxels: u = t, the warp is an exact shift,
  // so the interior structures' centres of gravity move by exactly t.
  const fs::path out = fs::temp_directory_path() / "brainshift_register_translation";
  fs::remove_all(out);
  RegistrationOptions o = coarse();
  o.skullContact = false;
  o.figures = false;
  const Eigen::Vector3d t(2.0, -4.0, 6.0);  // voxels are 2 mm
  ImageMeshOptions mo;  // the registration's own meshing, which is deterministic
  mo.sizeMm = o.meshSizeMm;
  mo.labels = {1, 2, 3, 4};  // the phantom's brain labels (the built-in 'brainshift' table's)
  const int nodeCount = meshLabelImage(readLabelImage(inputs().preopLabels), mo).nodeCount();
  const fs::path nodes = out.string() + "_nodes.txt";
  std::vector<int> all(static_cast<std::size_t>(nodeCount));
  std::iota(all.begin(), all.end(), 0);
  writeNodeFile(nodes, all, t);
  RegistrationInputs in = inputs();
  in.evidence.nodeDisplacements = nodes;
  const RegistrationOutcome r = runRegistration(in, o, out);
  ASSERT_TRUE(r.solve.converged()) << r.solve.message;
  expectInteriorShiftedBy(r, t);
  // The warp and report stages alone, from register's files, reproduce its outputs.
  WarpJobInputs wi;
  wi.mesh = out / "mesh_preop.vtu";
  wi.image = in.preopImage;
  wi.labels = in.preopLabels;
  const fs::path outWarp = out.string() + "_warp", outReport = out.string() + "_report";
  fs::remove_all(outWarp);
  fs::remove_all(outReport);
  runWarpJob(wi, outWarp);
  EXPECT_EQ(readLabelImage(outWarp / "warped_labels.nrrd").data, readLabelImage(out / "warped_labels.nrrd").data);
  ReportJobInputs ri;
  ri.preopLabels = in.preopLabels;
  ri.warpedLabels = outWarp / "warped_labels.nrrd";
  ri.field = outWarp / "displacement_field.nrrd";
  runReportJob(ri, {{3, "tumour"}}, outReport);
  const PointList cogs = readPointList(outReport / "cog_predicted.mrk.json"), pre = readPointList(outReport / "cog_preop.mrk.json");
  int tumours = 0;
  for (const auto& c : cogs.points)
    for (const auto& p : pre.points)
      if (c.label == "tumour" && p.label == "tumour") {
        ++tumours;
        EXPECT_LT((c.lps - p.lps - t).cwiseAbs().maxCoeff(), 0.05);
      }
  EXPECT_EQ(tumours, 1);
  // The modelling field (preop grid, for points) is t wherever the preop brain is, from
  // register and from the warp stage alike; a report refuses it as --field.
  for (const fs::path& dirOut : {out, outWarp}) {
    FieldDirection direction;
    const DisplacementImage m = readDisplacementField(dirOut / "displacement_field_modeling.nrrd", &direction);
    EXPECT_EQ(direction, FieldDirection::Modeling);
    // On the brain's box of the preop grid: same spacing and direction, fewer voxels.
    const LabelImage preopLabels = readLabelImage(in.preopLabels);
    EXPECT_LT(m.data.size(), preopLabels.data.size());
    EXPECT_LT((m.geometry.spacing - preopLabels.geometry.spacing).norm(), 1e-9);
    const Eigen::Vector3d corner = preopLabels.geometry.physicalToIndex(m.geometry.origin);
    EXPECT_LT((corner - corner.array().round().matrix()).norm(), 1e-6) << "the box is not on the preop grid";
    std::size_t brain = 0;
    double maxErr = 0;
    for (std::size_t v = 0; v < m.data.size(); ++v)
      if (m.data[v].norm() > 0) {
        ++brain;
        maxErr = std::max(maxErr, (m.data[v].cast<double>() - t).norm());
      }
    EXPECT_GT(brain, 10000u);
    EXPECT_LT(maxErr, 1e-4);
    readDisplacementField(dirOut / "displacement_field_modeling.h5", &direction);
    EXPECT_EQ(direction, FieldDirection::Modeling);
  }
  ri.field = out / "displacement_field_modeling.h5";
  EXPECT_THROW(runReportJob(ri, {{3, "tumour"}}, outReport.string() + "2"), InputError);

  // The node file must fit the mesh: one id too many is an input error naming the file.
  std::ofstream(nodes, std::ios::app) << nodeCount << " 0 0 0\n";
  const fs::path out2 = out.string() + "_bad";
  try {
    runRegistration(in, o, out2);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(nodes.filename().string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out2 / "solve.json"));
}

TEST(RegisterJob, SurfaceAwayFromTheBrainIsAnInputErrorNamingItAndWritesNothing) {
  const fs::path out = fs::temp_directory_path() / "brainshift_register_far_surface";
  fs::remove_all(out);
  const fs::path surf = out.string() + "_far.vtk";
  {
    std::ofstream f(surf);  // one triangle 500 mm away
    f << "# vtk DataFile Version 3.0\nSPACE=LPS\nASCII\nDATASET POLYDATA\nPOINTS 3 double\n"
         "500 500 500 510 500 500 500 510 500\nPOLYGONS 1 4\n3 0 1 2\n";
  }
  RegistrationInputs in = inputs();
  in.evidence.surface = surf;
  try {
    runRegistration(in, coarse(), out);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(surf.filename().string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out));
}

// A T1 that does not overlap the labelmap (another case, another frame) is refused before
// meshing, naming both files; nothing is written.
TEST(RegisterJob, T1AwayFromTheLabelsIsRefusedBeforeMeshing) {
  const fs::path out = fs::temp_directory_path() / "brainshift_register_far_t1";
  fs::remove_all(out);
  RegistrationInputs in = inputs();
  ScalarImage t1 = readScalarImage(in.preopImage);
  t1.geometry.origin.x() += 1000;
  const fs::path far = out.string() + "_t1.nrrd";
  writeScalarImage(t1, far);
  in.preopImage = far;
  try {
    runRegistration(in, coarse(), out);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(far.string()), std::string::npos) << m;
    EXPECT_NE(m.find(in.preopLabels.string()), std::string::npos) << m;
    EXPECT_NE(m.find("do not overlap"), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(out));
  fs::remove(far);
}

// A landmark just outside the brain is refused when its node is looked for; one far away
// (another case's file) already before meshing, from the files alone.
TEST(RegisterJob, LandmarkOutsideTheBrainIsAnInputErrorNamingIt) {
  const fs::path out = fs::temp_directory_path() / "brainshift_register_far_landmark";
  fs::remove_all(out);
  const fs::path a = out.string() + "_pre.mrk.json", b = out.string() + "_intra.mrk.json";
  auto refusal = [&](double z) -> std::string {
    writeMarkupsJson({"pre", {{"L1", Eigen::Vector3d(0, -17, z), ""}}}, a);
    writeMarkupsJson({"intra", {{"L1", Eigen::Vector3d(0, -17, z - 2), ""}}}, b);
    RegistrationInputs in = inputs();
    in.evidence.preopLandmarks = a;
    in.evidence.intraopLandmarks = b;
    try {
      runRegistration(in, coarse(), out);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(a.filename().string()), std::string::npos) << e.what();
      return e.what();
    }
    return "accepted";
  };
  const std::string far = refusal(200), near = refusal(95);  // the brain's box ends at z = 85 mm
  EXPECT_NE(far.find("the evidence lies 115.00 mm from the box of the brain's voxels"), std::string::npos) << far;
  EXPECT_NE(near.find("outside the brain"), std::string::npos) << near;
}

TEST(RegistrationScene, UnknownKeysAndMissingFilesAreNamed) {
  const fs::path dir = fs::temp_directory_path() / "brainshift_registration_scene";
  fs::create_directories(dir);
  auto expectError = [&](const std::string& text, const std::string& needle) {
    std::ofstream(dir / "s.json") << text;
    try {
      readRegistrationScene(dir / "s.json");
      FAIL() << "expected InputError for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const std::string preop = "\"preop\": {\"image\": \"" + (phantomCase() / "preop_t1.nrrd").string() +
                            "\", \"labels\": \"" + (phantomCase() / "preop_labels.nrrd").string() + "\"}";
  expectError("{" + preop + ", \"intraop\": {\"surface\": \"missing.vtp\"}}", "intraop.surface");
  expectError("{" + preop + ", \"intraop\": {}}", "no evidence");
  expectError("{" + preop + ", \"intraop\": {\"node_displacements\": \"" + (phantomCase() / "case.json").string() +
                  "\"}, \"model\": {\"mesh_size\": 4}}",
              "model.mesh_size");
  expectError("{" + preop + ", \"intraop\": {\"node_displacements\": \"" + (phantomCase() / "case.json").string() +
                  "\"}, \"model\": {\"tolerance_mm\": -1}}",
              "model.tolerance_mm");
}

// Every model choice reproduces a rigid translation of the brain surface (zero strain is
// the exact solution for any material, element and solver): the interior structures'
// centres of gravity move by exactly t. Voids: the ventricles' inner nodes are filled.
class RegisterModels : public ::testing::TestWithParam<int> {};

TEST_P(RegisterModels, SurfaceTranslationMovesTheInteriorRigidly) {
  const fs::path out = fs::temp_directory_path() / ("brainshift_register_models_" + std::to_string(::getpid()) + "_" +
                                                    std::to_string(GetParam()));
  fs::remove_all(out);
  RegistrationOptions o = coarse();
  o.skullContact = false;
  o.figures = false;
  o.fixedInferiorMm = 0;
  switch (GetParam()) {
    case 0: o.voidLabels = {2}; break;
    case 1:  // Newton on plain tets (its averaged-pressure tangent is minutes here: bench_solve)
      o.solver = RegistrationSolver::Newton;
      o.element = TetFormulation::Linear;
      o.parenchyma = NeoHookean::fromYoungPoisson(1000, 0.45);
      o.ventricleMaterial.reset();  // one material everywhere
      o.tumourStiffness = 1;
      break;
    case 2: o.element = TetFormulation::Quadratic; break;
    case 3: o.element = TetFormulation::Linear; o.parenchyma = NeoHookean::fromYoungPoisson(1000, 0.45); break;
  }
  const Eigen::Vector3d t(2.0, -4.0, 6.0);  // whole voxels (2 mm)
  ImageMeshOptions mo;
  mo.sizeMm = o.meshSizeMm;
  mo.labels = {1, 2, 3, 4};  // the phantom's brain labels (the built-in 'brainshift' table's)
  const TetMesh mesh = meshLabelImage(readLabelImage(inputs().preopLabels), mo);
  const fs::path nodes = out.string() + "_nodes.txt";
  writeNodeFile(nodes, exteriorNodes(mesh), t);
  RegistrationInputs in = inputs();
  in.evidence.nodeDisplacements = nodes;
  std::vector<std::pair<std::string, double>> progress;  // (stage, fraction) as reported
  o.progress = [&](const std::string& stage, double f) { progress.emplace_back(stage, f); };
  const RegistrationOutcome r = runRegistration(in, o, out);
  ASSERT_TRUE(r.solve.converged()) << r.solve.message;
  expectInteriorShiftedBy(r, t);
  // Progress: every stage in order, each from 0 to 1, fractions never decreasing.
  std::vector<std::string> stages;
  for (std::size_t k = 0; k < progress.size(); ++k) {
    if (stages.empty() || stages.back() != progress[k].first) {
      stages.push_back(progress[k].first);
      EXPECT_EQ(progress[k].second, 0.0) << progress[k].first;
    } else {
      EXPECT_GE(progress[k].second, progress[k - 1].second) << progress[k].first;
    }
    if (k + 1 == progress.size() || progress[k + 1].first != progress[k].first) {
      EXPECT_EQ(progress[k].second, 1.0) << progress[k].first;
    }
  }
  EXPECT_EQ(stages, (std::vector<std::string>{"read", "mesh", "setup", "solve", "warp", "report", "write"}));
  // The report says what was modelled.
  const std::string m = r.report.modelled;
  if (GetParam() == 0) {
    EXPECT_NE(m.find("label 2 ventricles: void"), std::string::npos) << m;
  }
  if (GetParam() == 1) {
    EXPECT_NE(m.find("Newton"), std::string::npos) << m;
  }
  if (GetParam() == 2) {
    EXPECT_NE(m.find("quadratic tets"), std::string::npos) << m;
  }
  if (GetParam() == 3) {
    EXPECT_NE(m.find("linear tets"), std::string::npos) << m;
  }
}

INSTANTIATE_TEST_SUITE_P(VoidNewtonQuadraticLinear, RegisterModels, ::testing::Values(0, 1, 2, 3));

// Structures by role, not by number: the phantom relabelled with FreeSurfer numbers (one flag
// and a tumour label named by flag), or as a .seg.nrrd with arbitrary values and its own
// segment names, gives the same mesh, solve and structure shifts as the phantom's own labels.
TEST(RegisterJob, LabelRolesByTableOrSegmentNamesGiveTheSameResult) {
  const fs::path dir = fs::temp_directory_path() / ("brainshift_register_roles_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const LabelImage labels = readLabelImage(inputs().preopLabels);
  const auto relabel = [&](const std::map<Label, Label>& to) {
    LabelImage r = labels;
    for (auto& v : r.data) v = to.at(v);
    return r;
  };
  // FreeSurfer: white matter 2, lateral ventricle 4, brainstem 16, CSF 24; the tumour 99 is not
  // in FreeSurfer's table (named by flag), nor is the skull's 165 (outside).
  const std::map<Label, Label> freesurfer{{0, 0}, {1, 2}, {2, 4}, {3, 99}, {4, 16}, {5, 24}, {6, 165}};
  const std::map<Label, Label> arbitrary{{0, 0}, {1, 7}, {2, 3}, {3, 12}, {4, 1}, {5, 9}, {6, 4}};
  writeLabelImage(relabel(freesurfer), dir / "aseg.nrrd");
  writeSegmentation(relabel(arbitrary),
                    {{7, "Brain parenchyma"}, {3, "Lateral ventricles"}, {12, "Tumor"}, {1, "Brain stem"}, {9, "CSF"}, {4, "Skull"}},
                    dir / "case.seg.nrrd");

  struct Run {
    RegistrationOutcome outcome;
    TetMesh mesh;
  };
  // Evidence from each case's own mesh: the exterior nodes of the top 15 mm pushed 3 mm down.
  const auto run = [&](const fs::path& labelFile, const std::map<Label, Label>& to, RegistrationOptions o,
                       const std::string& name) {
    ImageMeshOptions mo;
    mo.sizeMm = o.meshSizeMm;
    for (Label l : {1, 2, 3, 4}) mo.labels.push_back(to.at(l));
    std::sort(mo.labels.begin(), mo.labels.end());
    Run r;
    r.mesh = meshLabelImage(readLabelImage(labelFile), mo);
    const double top = r.mesh.X.row(2).maxCoeff();
    std::vector<int> cap;
    for (int n : exteriorNodes(r.mesh))
      if (r.mesh.X(2, n) > top - 15) cap.push_back(n);
    RegistrationInputs in = inputs();
    in.preopLabels = labelFile;
    in.evidence.nodeDisplacements = dir / (name + "_nodes.txt");
    writeNodeFile(in.evidence.nodeDisplacements, cap, Eigen::Vector3d(0, 0, -3));
    o.figures = false;
    r.outcome = runRegistration(in, o, dir / name);
    return r;
  };
  RegistrationOptions fsOptions = coarse();
  fsOptions.labelRoles.table = "freesurfer";
  fsOptions.labelRoles.tumour = std::vector<Label>{99};
  const std::map<Label, Label> same{{1, 1}, {2, 2}, {3, 3}, {4, 4}};
  const Run base = run(inputs().preopLabels, same, coarse(), "phantom");
  ASSERT_TRUE(base.outcome.solve.converged()) << base.outcome.solve.message;
  for (const auto& [name, to, options, file] :
       {std::tuple{"freesurfer", freesurfer, fsOptions, dir / "aseg.nrrd"},
        std::tuple{"segmentation", arbitrary, coarse(), dir / "case.seg.nrrd"}}) {
    SCOPED_TRACE(name);
    const Run r = run(file, to, options, name);
    ASSERT_TRUE(r.outcome.solve.converged()) << r.outcome.solve.message;
    ASSERT_EQ(r.mesh.nodeCount(), base.mesh.nodeCount());
    EXPECT_LT((r.mesh.X - base.mesh.X).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(r.outcome.solve.iterations, base.outcome.solve.iterations);
    EXPECT_NEAR(r.outcome.report.maxDisplacementMm, base.outcome.report.maxDisplacementMm, 1e-9);
    // The four meshed structures, each as the phantom's label it was renumbered from.
    ASSERT_EQ(r.outcome.report.structures.size(), 4u);
    for (const auto& s : base.outcome.report.structures) {
      const auto it = std::find_if(r.outcome.report.structures.begin(), r.outcome.report.structures.end(),
                                   [&](const StructureReport& t) { return t.label == to.at(s.label); });
      ASSERT_NE(it, r.outcome.report.structures.end()) << s.name;
      EXPECT_LT((it->predictedShift - s.predictedShift).cwiseAbs().maxCoeff(), 1e-9) << s.name << " as " << it->name;
    }
  }
  fs::remove_all(dir);
}

// Newton with the skull contact does not converge on the faceted outline: refused before any
// work, naming the options that make it run, with nothing written.
TEST(RegisterJob, NewtonWithTheFacetedSkullIsRefusedNamingTheOptions) {
  const fs::path out = fs::temp_directory_path() / ("brainshift_register_newton_contact_" + std::to_string(::getpid()));
  fs::remove_all(out);
  RegistrationOptions o = coarse();
  o.solver = RegistrationSolver::Newton;
  o.skullContact = true;
  o.skullSurface = SkullSurface::Faceted;
  try {
    runRegistration(inputs(), o, out);
    FAIL() << "Newton with the faceted skull ran";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--skull-surface smoothed"), std::string::npos) << m;
    EXPECT_NE(m.find("skull_surface"), std::string::npos) << m;
    EXPECT_NE(m.find("--no-contact"), std::string::npos) << m;
    EXPECT_NE(m.find("skull_contact"), std::string::npos) << m;
    EXPECT_NE(m.find("--solver newton"), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(out));
}

namespace {
// Registration inputs where a 40 mm patch of the top of the brain sinks 6 mm (a node file
// written to `nodes`) and the rest slides inside the outline.
RegistrationInputs sinkingPatch(const RegistrationOptions& o, const fs::path& nodes) {
  ImageMeshOptions mo;
  mo.sizeMm = o.meshSizeMm;
  mo.labels = {1, 2, 3, 4};  // the phantom's brain labels (the built-in 'brainshift' table's)
  const TetMesh mesh = meshLabelImage(readLabelImage(inputs().preopLabels), mo);
  const std::vector<int> exterior = exteriorNodes(mesh);
  double zTop = -1e9;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int n : exterior) zTop = std::max(zTop, mesh.X(2, n)), centre += mesh.X.col(n) / exterior.size();
  std::vector<int> patch;
  for (int n : exterior)
    if (mesh.X(2, n) > zTop - 15 && (mesh.X.col(n) - centre).head<2>().norm() < 20) patch.push_back(n);
  EXPECT_GE(patch.size(), 5u);
  writeNodeFile(nodes, patch, Eigen::Vector3d(0, 0, -6));
  RegistrationInputs in = inputs();
  in.evidence.nodeDisplacements = nodes;
  return in;
}

Eigen::MatrixXd meshDisplacement(const fs::path& dir) {
  MeshFields f;
  readMeshVtu(dir / "mesh_intraop.vtu", &f);
  return Eigen::MatrixXd(pointField(f, "displacement", "mesh_intraop.vtu"));
}
}  // namespace

// With the smoothed skull, Newton converges, and dynamic relaxation's answer is within its
// requested tolerance of Newton's at every node (issue: "DR's actual error against the
// Newton solution stays within its requested tolerance"), contact included (sinkingPatch).
TEST(RegisterJob, DynamicRelaxationIsWithinItsToleranceOfNewtonWithTheSmoothedSkull) {
  const fs::path base = fs::temp_directory_path() / ("brainshift_register_smoothed_skull_" + std::to_string(::getpid()));
  fs::remove_all(base);
  RegistrationOptions o = coarse();
  o.figures = false;
  o.skullSurface = SkullSurface::Smoothed;
  const fs::path nodes = base.string() + "_nodes.txt";
  const RegistrationInputs in = sinkingPatch(o, nodes);
  ASSERT_FALSE(HasFailure()) << "the patch has fewer than 5 nodes";
  o.solver = RegistrationSolver::Newton;
  const RegistrationOutcome rn = runRegistration(in, o, base / "newton");
  ASSERT_EQ(rn.solve.status, SolveStatus::Converged) << rn.solve.message;
  EXPECT_NE(rn.report.modelled.find("smoothed skull"), std::string::npos) << rn.report.modelled;
  o.solver = RegistrationSolver::DynamicRelaxation;
  o.toleranceMm = 0.01;
  const RegistrationOutcome rd = runRegistration(in, o, base / "dr");
  ASSERT_EQ(rd.solve.status, SolveStatus::Converged) << rd.solve.message;
  const Eigen::MatrixXd un = meshDisplacement(base / "newton"), ud = meshDisplacement(base / "dr");
  ASSERT_EQ(un.cols(), ud.cols());
  const double diff = (un - ud).colwise().norm().maxCoeff();
  std::printf("smoothed skull, 8 mm: max |u_DR - u_Newton| %.4f mm (DR tolerance %.3g mm), max |u| %.2f mm\n%s\n", diff,
              o.toleranceMm, un.colwise().norm().maxCoeff(), rn.solve.message.c_str());
  EXPECT_LT(diff, o.toleranceMm);
  // The skull took part: without it the same load moves the brain differently (by more than
  // the solvers' difference by far).
  o.skullContact = false;
  const RegistrationOutcome rf = runRegistration(in, o, base / "free");
  ASSERT_EQ(rf.solve.status, SolveStatus::Converged) << rf.solve.message;
  const double skullEffect = (meshDisplacement(base / "free") - ud).colwise().norm().maxCoeff();
  std::printf("without the skull: %.3f mm from the DR answer with it\n", skullEffect);
  EXPECT_GT(skullEffect, 100 * diff);
  fs::remove_all(base);
  fs::remove(nodes);
}

// With the faceted skull (the default), where Newton does not converge, dynamic relaxation
// at 0.01 mm is within that of its own answer at 1e-5 mm at every node. (The quotients
// estimating λmin scatter with contact; following each one instead of keeping the smallest
// stopped the default registration 0.04 mm from its converged answer.)
TEST(RegisterJob, DynamicRelaxationIsWithinItsToleranceWithTheFacetedSkull) {
  const fs::path base = fs::temp_directory_path() / ("brainshift_register_faceted_skull_" + std::to_string(::getpid()));
  fs::remove_all(base);
  RegistrationOptions o = coarse();
  o.figures = false;
  const fs::path nodes = base.string() + "_nodes.txt";
  const RegistrationInputs in = sinkingPatch(o, nodes);
  ASSERT_FALSE(HasFailure()) << "the patch has fewer than 5 nodes";
  o.toleranceMm = 1e-5;
  const RegistrationOutcome ref = runRegistration(in, o, base / "ref");
  ASSERT_EQ(ref.solve.status, SolveStatus::Converged) << ref.solve.message;
  o.toleranceMm = 0.01;
  const RegistrationOutcome r = runRegistration(in, o, base / "dr");
  ASSERT_EQ(r.solve.status, SolveStatus::Converged) << r.solve.message;
  const double diff = (meshDisplacement(base / "ref") - meshDisplacement(base / "dr")).colwise().norm().maxCoeff();
  std::printf("faceted skull, 8 mm: max |u_DR(0.01) - u_DR(1e-5)| %.4f mm (%d and %d steps)\n", diff, r.solve.iterations,
              ref.solve.iterations);
  EXPECT_LT(diff, o.toleranceMm);
  fs::remove_all(base);
  fs::remove(nodes);
}

TEST(RegistrationScene, ModelKeysReachTheOptionsAndBadValuesAreNamed) {
  const fs::path dir = fs::temp_directory_path() / ("brainshift_registration_scene_model_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string head = "{\"preop\": {\"image\": \"" + (phantomCase() / "preop_t1.nrrd").string() +
                           "\", \"labels\": \"" + (phantomCase() / "preop_labels.nrrd").string() +
                           "\"}, \"intraop\": {\"node_displacements\": \"" + (phantomCase() / "case.json").string() +
                           "\"}, \"model\": {";
  auto parse = [&](const std::string& model) {
    std::ofstream(dir / "s.json") << head << model << "}}";
    return readRegistrationScene(dir / "s.json").options;
  };
  const RegistrationOptions o = parse(
      "\"element\": \"quadratic\", \"solver\": \"newton\", \"void_labels\": [2], \"refine_evidence_mm\": 2,"
      "\"label_size_mm\": {\"3\": 2.5}, \"refine\": [{\"centre_lps_mm\": [1, 2, 3], \"radius_mm\": 20, \"size_mm\": 2}],"
      "\"materials\": [{\"labels\": [3], \"model\": \"neo-hookean\", \"E_Pa\": 9000, \"nu\": 0.45}],"
      "\"parenchyma\": {\"model\": \"ogden\", \"E_Pa\": 1200, \"alpha\": -4.7},"
      "\"skull_surface\": \"smoothed\", \"skull_spacing_mm\": 1.5");
  EXPECT_EQ(o.element, TetFormulation::Quadratic);
  EXPECT_EQ(o.skullSurface, SkullSurface::Smoothed);
  EXPECT_EQ(o.skullSpacingMm, 1.5);
  EXPECT_EQ(o.solver, RegistrationSolver::Newton);
  EXPECT_EQ(o.voidLabels, std::set<Label>{2});
  EXPECT_EQ(o.evidenceRefineMm, 2.0);
  EXPECT_EQ(o.labelSizeMm.at(3), 2.5);
  ASSERT_EQ(o.refine.size(), 1u);
  EXPECT_EQ(o.refine[0].centreMm, Eigen::Vector3d(1, 2, 3));
  ASSERT_EQ(o.materials.size(), 1u);  // replaces the defaults
  EXPECT_TRUE(std::holds_alternative<NeoHookean>(o.materials.at(3)));
  EXPECT_TRUE(std::holds_alternative<Ogden>(o.parenchyma));
  auto expectError = [&](const std::string& model, const std::string& needle) {
    try {
      parse(model);
      FAIL() << "expected InputError for " << model;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError("\"element\": \"p2\"", "model.element");
  expectError("\"solver\": \"cg\"", "model.solver");
  expectError("\"solver\": \"newton\", \"tolerance_mm\": 0.01", "model.tolerance_mm");  // DR's only
  expectError("\"evidence_smoothing_mm\": -1", "model.evidence_smoothing_mm");
  expectError("\"skull_surface\": \"spline\"", "model.skull_surface");
  expectError("\"skull_spacing_mm\": 0", "model.skull_spacing_mm");
  expectError("\"materials\": [{\"labels\": [3], \"model\": \"neo-hookean\", \"E_Pa\": 900, \"nu\": 0.5}]", "materials[0]");
  expectError("\"parenchyma\": {\"model\": \"bimodular\", \"labels\": [1]}", "model.parenchyma");
  expectError("\"relative_stiffness\": {\"3\": 0}", "model.relative_stiffness.3");
  expectError("\"relative_stiffness\": [3]", "model.relative_stiffness");
  // The tumour is the parenchyma's law 3× stiffer, whichever law that is; a label with its
  // own material keeps it.
  const RegistrationOptions bm = parse("\"parenchyma\": {\"model\": \"bimodular\", \"E_compression_Pa\": 1800, "
                                       "\"E_extension_Pa\": 900, \"nu\": 0.49}, \"relative_stiffness\": {\"3\": 2}");
  const Material tumour = labelMaterial(bm, 3, LabelRole::Tumour);
  ASSERT_TRUE(std::holds_alternative<Bimodular>(tumour));
  EXPECT_NEAR(std::get<Bimodular>(tumour).muCompression, 2 * std::get<Bimodular>(bm.parenchyma).muCompression, 1e-9);
  EXPECT_TRUE(std::holds_alternative<NeoHookean>(labelMaterial(bm, 2, LabelRole::Ventricles)));
  EXPECT_TRUE(std::holds_alternative<Bimodular>(labelMaterial(bm, 1, LabelRole::Brain)));
  // Without a per-label factor the tumour role's factor applies (3x by default).
  EXPECT_NEAR(smallStrainModuli(labelMaterial(bm, 9, LabelRole::Tumour)).mu,
              3 * smallStrainModuli(bm.parenchyma).mu, 1e-6 * smallStrainModuli(bm.parenchyma).mu);
  // A factor for a label that has its own material would be ignored: refused, naming it.
  expectError("\"materials\": [{\"labels\": [2], \"model\": \"neo-hookean\", \"E_Pa\": 50, \"nu\": 0.1}], "
              "\"relative_stiffness\": {\"2\": 5}", "model.relative_stiffness.2");
  // `materials` without the tumour keeps its default 3x (the two keys are independent).
  const RegistrationOptions mats = parse("\"materials\": [{\"labels\": [2], \"model\": \"neo-hookean\", \"E_Pa\": 50, \"nu\": 0.1}]");
  EXPECT_NEAR(smallStrainModuli(labelMaterial(mats, 3, LabelRole::Tumour)).mu, 3 * smallStrainModuli(mats.parenchyma).mu, 1e-9);
  EXPECT_TRUE(std::holds_alternative<NeoHookean>(labelMaterial(mats, 2, LabelRole::Ventricles)));
  // The ventricles' law by role, or the parenchyma's.
  EXPECT_FALSE(parse("\"ventricle_material\": \"parenchyma\"").ventricleMaterial.has_value());
  EXPECT_NEAR(parse("\"tumour_stiffness\": 5").tumourStiffness, 5, 0);
  expectError("\"tumour_stiffness\": 0", "model.tumour_stiffness");
  expectError("\"refine\": [{\"centre_lps_mm\": [1, 2, 3], \"radius_mm\": -1, \"size_mm\": 2}]", "refine[0].radius_mm");
  // Label roles: lists of values or "none"; a table name or file.
  const RegistrationOptions roles = parse("\"label_roles\": {\"table\": \"freesurfer\", \"tumour\": [99], \"fixed\": \"none\"}");
  EXPECT_EQ(roles.labelRoles.table, "freesurfer");
  ASSERT_TRUE(roles.labelRoles.tumour.has_value());
  EXPECT_EQ(*roles.labelRoles.tumour, std::vector<Label>{99});
  ASSERT_TRUE(roles.labelRoles.fixed.has_value());
  EXPECT_TRUE(roles.labelRoles.fixed->empty());
  EXPECT_FALSE(roles.labelRoles.brain.has_value());
  expectError("\"label_roles\": {\"fixed\": [0]}", "model.label_roles.fixed");
  expectError("\"label_roles\": {\"tumor\": [3]}", "tumor");
  expectError("\"labels\": [1, 2, 3]", "model.labels");  // the old key: unknown
  // A void label must be meshed: checked when the job runs.
  RegistrationOptions bad = coarse();
  bad.voidLabels = {7};
  RegistrationInputs in = inputs();
  in.evidence.nodeDisplacements = phantomCase() / "case.json";
  EXPECT_THROW(runRegistration(in, bad, dir / "out"), InputError);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RegisterJob, IntraopBrainLabelmapDrivesTheNodesItsOutlineLeft) {
  // Intraop labelmap = preop labels with a spherical cap of the brain's top carved out (as
  // if the cortex under a craniotomy sank): the nodes there, and only there, are driven,
  // inwards, by about the cap's depth.
  const fs::path dir = fs::temp_directory_path() / ("brainshift_register_labelmap_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  LabelImage intra = readLabelImage(inputs().preopLabels);
  ImageMeshOptions mo;
  mo.sizeMm = 8.0;
  mo.labels = {1, 2, 3, 4};
  const TetMesh mesh = meshLabelImage(intra, mo);
  Eigen::Vector3d top(0, 0, -1e9);
  for (int n : exteriorNodes(mesh))
    if (mesh.X(2, n) > top.z()) top = mesh.X.col(n);
  const double R = 20.0, depth = 6.0;
  const Eigen::Vector3d c = top + Eigen::Vector3d(0, 0, R - depth);  // the cap reaches `depth` below the top
  const auto& g = intra.geometry;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        Label& l = intra.data[g.linear(i, j, k)];
        if (l >= 1 && l <= 4 && (g.indexToPhysical(Eigen::Vector3d(i, j, k)) - c).norm() < R) l = 5;
      }
  writeLabelImage(intra, dir / "intra.nrrd");
  IntraopEvidence ev;
  ev.brainLabelmap = dir / "intra.nrrd";
  const EvidenceLoads loads = evidenceLoads(ev, mesh);
  ASSERT_GT(loads.labelmapNodes, 3);
  // Flat tets of cap nodes, all projected onto the concave dent, would invert: left undriven.
  // So are tets of three driven nodes that invert with the fourth moved by their mean.
  EXPECT_LE(static_cast<int>(loads.ids.size()), loads.labelmapNodes);
  ASSERT_GT(loads.ids.size(), 3u);
  int checked = 0;
  for (int t = 0; t < mesh.tetCount(); ++t) {
    int drivenCorners = 0;
    for (int a = 0; a < 4; ++a)
      drivenCorners += std::count(loads.ids.begin(), loads.ids.end(), mesh.tets(a, t)) > 0;
    if (drivenCorners < 3) continue;
    auto driven = [&](int n) { return std::find(loads.ids.begin(), loads.ids.end(), n) != loads.ids.end(); };
    auto drivenU = [&](int n) { return Eigen::Vector3d(loads.u.col(std::find(loads.ids.begin(), loads.ids.end(), n) - loads.ids.begin())); };
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a)
      if (driven(mesh.tets(a, t))) mean += drivenU(mesh.tets(a, t)) / drivenCorners;
    auto u = [&](int n) { return driven(n) ? drivenU(n) : mean; };
    Eigen::Matrix3d D0, D1;
    for (int a = 1; a < 4; ++a) {
      D0.col(a - 1) = mesh.X.col(mesh.tets(a, t)) - mesh.X.col(mesh.tets(0, t));
      D1.col(a - 1) = D0.col(a - 1) + u(mesh.tets(a, t)) - u(mesh.tets(0, t));
    }
    EXPECT_GE(D1.determinant() / D0.determinant(), 0.2) << "tet " << t << " (" << drivenCorners << " driven corners)";
    ++checked;
  }
  EXPECT_GT(checked, 0);
  double maxShift = 0;
  for (std::size_t k = 0; k < loads.ids.size(); ++k) {
    const Eigen::Vector3d x = mesh.X.col(loads.ids[k]), d = loads.u.col(static_cast<Eigen::Index>(k));
    EXPECT_LT((x - c).norm(), R + 1.0) << "driven node outside the carved cap at " << x.transpose();
    EXPECT_LT(d.dot(c - x), 0.0) << "a driven node moves away from the sunken surface";  // inwards = away from c
    maxShift = std::max(maxShift, d.norm());
  }
  EXPECT_NEAR(maxShift, depth, 2.0);  // 2 mm voxels, 1 mm smoothing
  // Unchanged brain outline: nothing to drive, an error naming the file.
  writeLabelImage(readLabelImage(inputs().preopLabels), dir / "same.nrrd");
  ev.brainLabelmap = dir / "same.nrrd";
  try {
    evidenceLoads(ev, mesh);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("same.nrrd"), std::string::npos) << e.what();
  }
}

// A driven face turned over (its three driven nodes rotated by 180° about the in-plane line
// y = 1/3, so their mean displacement is zero): J = −1 with the fourth node moved by that
// mean, and halfway along the ramp nodes 0 and 2 coincide (J = 0 wherever node 3 is). The
// three are left undriven; a driven node of another tet stays.
TEST(RegisterJob, EvidenceThatTurnsADrivenFaceOverItsTetLeavesTheFaceUndriven) {
  TetMesh mesh;
  mesh.X.resize(3, 8);
  mesh.X << 0, 1, 0, 0, 10, 11, 10, 10,  //
      0, 0, 1, 0, 0, 0, 1, 0,            //
      0, 0, 0, 1, 0, 0, 0, 1;
  mesh.tets.resize(4, 2);
  mesh.tets << 0, 4, 1, 5, 2, 6, 3, 7;
  mesh.labels = Eigen::VectorXi::Constant(2, 1);
  ASSERT_GT(tetVolume(mesh, 0), 0);
  const fs::path file = fs::temp_directory_path() / "brainshift_turned_face_nodes.txt";
  {
    std::ofstream f(file);
    f << "0 0 0.6666666667 0\n1 0 0.6666666667 0\n2 0 -1.3333333333 0\n5 0.1 0 0\n";
  }
  IntraopEvidence ev;
  ev.nodeDisplacements = file;
  const EvidenceLoads loads = evidenceLoads(ev, mesh);
  EXPECT_EQ(loads.ids, std::vector<int>{5});
  bool said = false;
  for (const auto& line : loads.summary) said |= line.find("3 nodes left undriven") != std::string::npos;
  EXPECT_TRUE(said);
  fs::remove(file);
}
