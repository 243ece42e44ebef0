// Dynamic relaxation against Newton on the phantom's craniotomy scene (coarse 8 mm mesh):
// DR's actual displacement error, measured against the Newton reference, stays within the
// tolerance it was asked for.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/stopwatch.h"
#include "fem/dynamic_relaxation.h"
#include "fem/newton_solver.h"
#include "image/image_io.h"
#include "mesh/image_mesher.h"
#include "phantom_writer.h"
#include "pipeline/scene.h"
#include "pipeline/solve_job.h"

using namespace brainshift;
namespace fs = std::filesystem;

TEST(CraniotomySolvers, DynamicRelaxationErrorAgainstNewtonIsWithinItsTolerance) {
  auto t0 = Clock::now();
  auto lap = [&](const char* what) {
    std::printf("  %s: %.1f s (wall, shared machine)\n", what, secondsSince(t0));
    t0 = Clock::now();
  };
  const fs::path dir = fs::temp_directory_path() / "brainshift_craniotomy_solvers_test";
  fs::remove_all(dir);
  PhantomOptions po;
  po.spacing = 2.0;
  writePhantomCase(makePhantom(po), po, dir);
  lap("phantom");
  Scene scene = readScene(dir / "craniotomy_scene.json");
  scene.mesh.meshing.sizeMm = 8.0;
  const TetMesh mesh = meshLabelImage(readLabelImage(scene.mesh.labelmap), scene.mesh.meshing);
  lap("mesh");
  const SceneLoads loads = resolveScene(scene, mesh);
  FeModelOptions mo;
  mo.formulation = sceneFormulation(scene);
  const FeModel model(mesh, sceneRegions(scene), mo);
  const BoundaryConditions bc = sceneBoundaryConditions(loads, model, mesh);
  Eigen::Matrix3Xd un;
  const SolveReport rn = solveNewton(model, bc, un);
  ASSERT_EQ(rn.status, SolveStatus::Converged) << rn.message;
  lap("Newton");
  for (const auto& ph : rn.timings) std::printf("    Newton %s: %.2f s\n", ph.name.c_str(), ph.seconds);
  std::printf("%d nodes, %d tets; %s\n", mesh.nodeCount(), mesh.tetCount(), rn.message.c_str());
  for (double tol : {0.1, 0.01}) {
    DynamicRelaxationOptions o;
    o.tolerance = tol;
    Eigen::Matrix3Xd ud;
    const SolveReport rd = solveDynamicRelaxation(model, bc, ud, o);
    ASSERT_EQ(rd.status, SolveStatus::Converged) << rd.message;
    lap("dynamic relaxation");
    const double err = (ud - un).colwise().norm().maxCoeff();
    std::printf("DR tolerance %.3g mm: max nodal |u_DR - u_Newton| = %.4g mm (estimate %.3g mm, %d steps); max |u| %.3g mm\n",
                tol, err, rd.errorEstimate, rd.iterations, un.colwise().norm().maxCoeff());
    EXPECT_LE(err, tol) << rd.message;
  }
}
