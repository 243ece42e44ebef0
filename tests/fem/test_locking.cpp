#include <gtest/gtest.h>

#include "fem/newton_solver.h"
#include "fem_test_util.h"
#include "surface_load.h"

using namespace brainshift;
using namespace brainshift::test;

namespace {
struct Result {
  double compliance, bulge;
};
// Quarter of a 20×20×10 mm block (symmetry planes x = 10, y = 10, frictionless base
// z = 0), nearly incompressible neo-Hookean (E = 3000 Pa, ν = 0.4999), loaded on top by
// a smooth bump pressure 300 cos²·cos² Pa peaking at the block's centre: compression
// with lateral flow, no singularities. Measures: the load's work (compliance) and the
// lateral bulge of the free side face at mid-height.
Result quarterBlock(TetFormulation f, int n) {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = n;
  o.size = Eigen::Vector3d(10, 10, 10);
  o.jitter = 0.1;
  const TetMesh mesh = boxMesh(o);
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.4999), 1e-6}}, {f, 0});
  BoundaryConditions bc;
  for (int k = 0; k < mesh.nodeCount(); ++k) {
    const Eigen::Vector3d x = mesh.X.col(k);
    PrescribedDisplacement p;
    p.node = k;
    p.active = {std::abs(x.x() - 10) < 1e-9, std::abs(x.y() - 10) < 1e-9, x.z() < 1e-9};
    if (p.active[0] || p.active[1] || p.active[2]) bc.prescribed.push_back(p);
  }
  const Eigen::Matrix3Xd load = tractionLoad(
      model, mesh, [](const Eigen::Vector3d& c) { return c.z() > 10 - 1e-9; },
      [](const Eigen::Vector3d& x) {
        const double c = std::cos(M_PI * (x.x() - 10) / 20) * std::cos(M_PI * (x.y() - 10) / 20);
        return Eigen::Vector3d(0, 0, -300 * c * c);
      });
  for (int k = 0; k < model.nodeCount(); ++k)
    if (load.col(k).squaredNorm() > 0) bc.forces.push_back({k, load.col(k)});
  Eigen::Matrix3Xd u;
  const SolveReport rep = solveNewton(model, bc, u);
  EXPECT_EQ(rep.status, SolveStatus::Converged) << rep.message;
  Result r{0, 0};
  for (const auto& fo : bc.forces) r.compliance += fo.f.dot(u.col(fo.node));
  int best = 0;
  double bd = 1e9;
  for (int k = 0; k < model.nodeCount(); ++k) {
    const double d = (model.referencePositions().col(k) - Eigen::Vector3d(0, 10, 5)).norm();
    if (d < bd) {
      bd = d;
      best = k;
    }
  }
  r.bulge = -u(0, best);
  return r;
}
}  // namespace

// Volumetric locking: nodal-averaged-pressure linear tets within 2 % of the quadratic
// reference on the same 8×8×8-cell mesh; plain linear tets far too stiff.
TEST(Locking, NodalAveragedPressureTetsMatchQuadraticReference) {
  const Result ref = quarterBlock(TetFormulation::Quadratic, 8);
  const Result anp = quarterBlock(TetFormulation::NodalAveragedPressure, 8);
  const Result lin = quarterBlock(TetFormulation::Linear, 8);
  auto pct = [](double a, double b) { return 100 * (a - b) / b; };
  std::printf("locking (nu = 0.4999): compliance  quadratic %.2f uJ | nodal-avg-pressure %.2f (%+.2f %%) | plain linear %.2f (%+.2f %%)\n",
              ref.compliance, anp.compliance, pct(anp.compliance, ref.compliance), lin.compliance,
              pct(lin.compliance, ref.compliance));
  std::printf("                        side bulge  quadratic %.4f mm | nodal-avg-pressure %.4f (%+.2f %%) | plain linear %.4f (%+.2f %%)\n",
              ref.bulge, anp.bulge, pct(anp.bulge, ref.bulge), lin.bulge, pct(lin.bulge, ref.bulge));
  EXPECT_LT(std::abs(pct(anp.compliance, ref.compliance)), 2.0);
  EXPECT_LT(std::abs(pct(anp.bulge, ref.bulge)), 2.0);
  EXPECT_LT(pct(lin.compliance, ref.compliance), -10.0);  // visibly too stiff
  EXPECT_LT(pct(lin.bulge, ref.bulge), -10.0);
}
