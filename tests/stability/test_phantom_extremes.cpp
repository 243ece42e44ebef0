// Extremes on the synthetic phantom: a 20 mm cortical shift (2.5× the craniotomy scene's)
// and a tumour of a single voxel, through the solve job, the mesher and the registration.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "image/image_io.h"
#include "mesh/image_mesher.h"
#include "mesh/mesh_io.h"
#include "phantom_writer.h"
#include "pipeline/register_job.h"
#include "pipeline/scene.h"
#include "pipeline/solve_job.h"
#include "stability_util.h"

using namespace brainshift;
using namespace brainshift::stability;
namespace fs = std::filesystem;

namespace {
// Writes a 2 mm phantom case into `dir`.
const fs::path& phantomCase(const fs::path& dir) {
  PhantomOptions po;
  po.spacing = 2.0;
  writePhantomCase(makePhantom(po), po, dir);
  return dir;
}
}  // namespace

// The craniotomy scene with its cortical patch moved 20 mm instead of 8 (8 mm mesh): the
// solve ends Converged with min J > 0 and a finite result.vtu whose largest displacement is
// the imposed 20 mm — or, if the tissue cannot take it, InvertedElement naming the element
// and its position, with only solve.json written. Either way u is finite.
TEST(CorticalShift, TwentyMillimetresConvergesOrNamesTheInvertedElement) {
  const ScratchDir scratch("shift20");
  const fs::path& dir = phantomCase(scratch.path);
  Scene scene = readScene(dir / "craniotomy_scene.json");
  scene.mesh.meshing.sizeMm = 8.0;
  int driven = 0;
  for (auto& bc : scene.boundaryConditions)
    if (bc.type == SceneBoundaryCondition::Type::Displacement) {
      ASSERT_NEAR(bc.value.norm(), 8.0, 1e-9);
      bc.value *= 20.0 / 8.0;
      ++driven;
    }
  ASSERT_EQ(driven, 1);
  const fs::path out = dir / "out";
  const SolveJobReport r = runSolveJob(scene, out, false);
  std::printf("20 mm cortical shift, %d nodes / %d tets: %s\n", r.nodes, r.tets, r.solve.message.c_str());
  const nlohmann::json rep = nlohmann::json::parse(std::ifstream(out / "solve.json"));
  EXPECT_EQ(rep["status"], toString(r.solve.status));
  EXPECT_TRUE(std::isfinite(r.maxDisplacementMm));
  ASSERT_TRUE(r.solve.status == SolveStatus::Converged || r.solve.status == SolveStatus::InvertedElement)
      << r.solve.message;
  if (r.solve.converged()) {
    EXPECT_GT(r.solve.minJ, 0.0);
    EXPECT_NEAR(r.maxDisplacementMm, 20.0, 0.5);  // the driven patch; nothing overshoots
    MeshFields f;
    readMeshVtu(out / "result.vtu", &f);
    const Eigen::MatrixXd& u = pointField(f, "displacement", "result.vtu");
    EXPECT_TRUE(u.allFinite());
    EXPECT_EQ(filesIn(out), (std::set<std::string>{"result.vtu", "solve.json"}));
  } else {
    EXPECT_GE(r.solve.invertedElement, 0);
    EXPECT_TRUE(r.solve.invertedPosition.allFinite());
    ASSERT_TRUE(rep.contains("inverted_element"));
    EXPECT_EQ(rep["inverted_element"]["id"], r.solve.invertedElement);
    EXPECT_EQ(filesIn(out), std::set<std::string>{"solve.json"});
  }
}

// A tumour of one voxel (the phantom's tumour replaced by parenchyma, one voxel of label 3
// left in the middle of it). The designed behaviour: meshing succeeds with a valid mesh
// (positive tets, finite nodes; CGAL keeps the voxel as a few label-3 tets at 8 mm), and the
// registration runs through with the tumour reported (zero evidence: zero shift).
TEST(OneVoxelLabel, MeshIsValidAndRegistrationRuns) {
  const ScratchDir scratch("one_voxel");
  const fs::path& dir = phantomCase(scratch.path);
  LabelImage labels = readLabelImage(dir / "preop_labels.nrrd");
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int n = 0;
  for (int k = 0; k < labels.geometry.size[2]; ++k)
    for (int j = 0; j < labels.geometry.size[1]; ++j)
      for (int i = 0; i < labels.geometry.size[0]; ++i) {
        Label& l = labels.data[labels.geometry.linear(i, j, k)];
        if (l == kTumour) l = kParenchyma, centre += Eigen::Vector3d(i, j, k), ++n;
      }
  ASSERT_GT(n, 0);
  centre = (centre / n).array().round();
  labels.data[labels.geometry.linear(int(centre[0]), int(centre[1]), int(centre[2]))] = kTumour;
  writeLabelImage(labels, dir / "one_voxel_labels.nrrd");

  ImageMeshOptions mo;
  mo.sizeMm = 8.0;
  mo.labels = {1, 2, 3, 4};
  const TetMesh mesh = meshLabelImage(readLabelImage(dir / "one_voxel_labels.nrrd"), mo);
  int tumourTets = 0;
  double minV = 1e300;
  for (int t = 0; t < mesh.tetCount(); ++t) {
    tumourTets += mesh.labels[t] == kTumour;
    minV = std::min(minV, tetVolume(mesh, t));
  }
  std::printf("one-voxel tumour: %d nodes, %d tets, %d of label 3, min volume %.3g mm^3\n", mesh.nodeCount(),
              mesh.tetCount(), tumourTets, minV);
  EXPECT_GT(mesh.tetCount(), 100);
  EXPECT_TRUE(mesh.X.allFinite());
  EXPECT_GT(minV, 0.0);

  RegistrationInputs in;
  in.preopImage = dir / "preop_t1.nrrd";
  in.preopLabels = dir / "one_voxel_labels.nrrd";
  in.evidence.nodeDisplacements = dir / "nodes.txt";
  {
    std::ofstream f(in.evidence.nodeDisplacements);
    for (int i = 0; i < 20; ++i) f << i << " 0 0 0\n";
  }
  RegistrationOptions o;
  o.meshSizeMm = 8.0;
  o.figures = false;
  const fs::path out = dir / "out";
  ASSERT_GT(tumourTets, 0);  // the 8 mm mesh keeps the voxel as a few tets
  const RegistrationOutcome r = runRegistration(in, o, out);
  ASSERT_TRUE(r.solve.converged()) << r.solve.message;
  EXPECT_GT(r.solve.minJ, 0.0);
  int tumour = 0;
  for (const auto& st : r.report.structures)
    if (st.name == "tumour") {
      ++tumour;
      EXPECT_TRUE(st.predictedShift.allFinite());
      EXPECT_LT(st.predictedShift.norm(), 1e-6);  // zero evidence: no shift
    }
  EXPECT_EQ(tumour, 1);
  EXPECT_TRUE(fs::exists(out / "warped_labels.nrrd"));
}
