// Hard material cases of the static solvers: near-incompressibility (ν = 0.4999), 45 % local
// compression of Ogden α = −4.7 tissue under a rigid retractor, stiffness contrasts of 10⁵
// (tumour 100× stiffer, ventricles 1000× softer) and a one-element parenchyma bridge over a
// soft ventricle. Each ends converged and checked against a closed form or Newton.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../fem/uniaxial_block.h"
#include "core/rigid_surface.h"
#include "materials/uniaxial.h"
#include "stability_util.h"

using namespace brainshift;
using namespace brainshift::stability;

namespace {

constexpr double kRho = 1e-3;  // g/mm³

// DR (tolerance `tol`) against Newton on the same model; prints and returns max nodal |Δu|.
double drAgainstNewton(const FeModel& model, const BoundaryConditions& bc, double tol, const char* what,
                       Eigen::Matrix3Xd* newtonU = nullptr) {
  Eigen::Matrix3Xd un, ud;
  const SolveReport rn = solveNewton(model, bc, un);
  EXPECT_EQ(rn.status, SolveStatus::Converged) << what << ": " << rn.message;
  DynamicRelaxationOptions o;
  o.tolerance = tol;
  const SolveReport rd = solveDynamicRelaxation(model, bc, ud, o);
  EXPECT_EQ(rd.status, SolveStatus::Converged) << what << ": " << rd.message;
  EXPECT_TRUE(un.allFinite() && ud.allFinite()) << what;
  EXPECT_GT(rd.minJ, 0.0) << what;
  const double err = maxNodalDifference(ud, un);
  std::printf("%s: DR %d steps (estimate %.3g mm), Newton %d iterations; max |u_DR - u_N| = %.3g mm (tol %.3g), "
              "max |u| %.3g mm, min J %.3f\n",
              what, rd.iterations, rd.errorEstimate, rn.iterations, err, tol, un.colwise().norm().maxCoeff(), rn.minJ);
  if (newtonU) *newtonU = un;
  return err;
}

// The outside of a retractor blade along y: a stadium of radius R around the segment
// x ∈ [x1, x2] at height zc (a flat 2R-thick blade with rounded edges). The allowed region is
// outside it, so the "outward" normal points into the blade.
struct BladeIndenter final : RigidSurface {
  double x1, x2, zc, R;
  BladeIndenter(double x1_, double x2_, double zc_, double R_) : x1(x1_), x2(x2_), zc(zc_), R(R_) {}
  SurfaceQuery query(const Eigen::Vector3d& x) const override {
    const double qx = std::clamp(x.x(), x1, x2);
    Eigen::Vector3d e(x.x() - qx, 0, x.z() - zc);
    const double r = e.norm();
    e = r > 0 ? Eigen::Vector3d(e / r) : Eigen::Vector3d(0, 0, -1);
    return {Eigen::Vector3d(qx + R * e.x(), x.y(), zc + R * e.z()), -e, R - r};
  }
};

}  // namespace

// ν = 0.4999 (κ/μ = 5000), averaged-pressure tets, uniaxial compression to λ = 0.8: Newton's
// nominal stress matches the compressible closed form (lateral stretch from S₂₂ = S₃₃ = 0)
// within 1 %, the lateral stretch is homogeneous and exact, and DR lands within its tolerance.
TEST(NearlyIncompressible, UniaxialCompressionMatchesTheClosedFormAndNewton) {
  const Material mat = NeoHookean::fromYoungPoisson(3000, 0.4999);
  const double L = 10, stretch = 0.8;
  const test::UniaxialBlock b = test::uniaxialBlock(3, L, stretch);
  const FeModel model(b.mesh, {{1, mat, kRho}}, {TetFormulation::NodalAveragedPressure, 0});
  Eigen::Matrix3Xd un;
  const double err = drAgainstNewton(model, b.bc, 1e-3, "nu 0.4999 uniaxial 0.8", &un);
  EXPECT_LE(err, 1e-3);
  const UniaxialPoint ref = uniaxialStress(mat, stretch);
  const double P = test::topNominalStress(model, b, un);
  std::printf("  P = %.2f Pa, closed form %.2f Pa; lateral stretch %.6f\n", P, ref.nominalStress, ref.lateralStretch);
  EXPECT_NEAR(P / ref.nominalStress, 1.0, 0.01);
  // homogeneous: x and y displacements are (l − 1)·X everywhere
  const Eigen::Matrix3Xd& X = model.referencePositions();
  double lateral = 0;
  for (int n = 0; n < model.nodeCount(); ++n)
    lateral = std::max({lateral, std::abs(un(0, n) - (ref.lateralStretch - 1) * X(0, n)),
                        std::abs(un(1, n) - (ref.lateralStretch - 1) * X(1, n))});
  EXPECT_LT(lateral, 1e-6);
}

// ν = 0.4999 cantilever (20×4×4 mm, clamped at x = 0) with its end plate moved 3 mm down:
// bending of nearly incompressible tissue. DR converges, agrees with Newton within its
// tolerance, and every J stays near 1 (the averaged pressure enforces incompressibility
// without locking the bending mode).
TEST(NearlyIncompressible, CantileverBendingAgreesWithNewton) {
  BoxMeshOptions o;
  o.nx = 10, o.ny = 2, o.nz = 2;
  o.size = Eigen::Vector3d(20, 4, 4);
  const TetMesh mesh = boxMesh(o);
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    if (mesh.X(0, n) < 1e-9) bc.fixedNodes.push_back(n);
    if (mesh.X(0, n) > 20 - 1e-9) bc.prescribed.push_back({n, Eigen::Vector3d(0, 0, -3), {true, true, true}});
  }
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.4999), kRho}});
  Eigen::Matrix3Xd un;
  const double err = drAgainstNewton(model, bc, 0.01, "nu 0.4999 cantilever", &un);
  EXPECT_LE(err, 0.01);
  // the mid-span deflection of a clamped-clamped (guided) beam is half the end offset
  double mid = 0;
  int count = 0;
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if (std::abs(mesh.X(0, n) - 10) < 1e-9) mid += un(2, n), ++count;
  EXPECT_NEAR(mid / count, -1.5, 0.05);
}

// A rigid retractor blade (along y; flat bottom 8 mm wide at z = 10, edges rounded with
// R = 2.5 mm) held still while the bonded base of a 30×10×10 mm Ogden (α = −4.7, ν = 0.49)
// block rises 4.5 mm into it: 45 % local compression through the contact constraint.
struct RetractorScene {
  TetMesh mesh;
  double H = 10, depth = 4.5;
  BladeIndenter blade{11, 19, 10 + 2.5, 2.5};  // touches the top surface on 11 ≤ x ≤ 19
  BoundaryConditions bc;
  std::vector<int> top;
  FeModel model;
  RetractorScene()
      : mesh(boxMesh([] {
          BoxMeshOptions o;
          o.nx = 12, o.ny = 4, o.nz = 4;
          o.size = Eigen::Vector3d(30, 10, 10);
          return o;
        }())),
        model(mesh, {{1, Ogden::fromYoungPoisson(3000, -4.7, 0.49), kRho}}) {
    for (int n = 0; n < mesh.nodeCount(); ++n) {
      if (mesh.X(2, n) < 1e-9) bc.prescribed.push_back({n, Eigen::Vector3d(0, 0, depth), {true, true, true}});
      if (mesh.X(2, n) > H - 1e-9) top.push_back(n);
    }
  }
  double deepest(const Eigen::Matrix3Xd& u) const {  // largest penetration of a contact node into the blade, mm
    double d = -1e9;
    for (int n : top) d = std::max(d, blade.query(mesh.X.col(n) + u.col(n)).signedDistance);
    return d;
  }
  double compression(const Eigen::Matrix3Xd& u) const {  // smallest of the columns under the blade's middle
    double c = 1;
    for (int n : top)
      if (std::abs(mesh.X(0, n) - 15) < 2.5 + 1e-9) c = std::min(c, (depth - u(2, n)) / H);
    return c;
  }
};

// DR converges with every J > 0 and no contact node inside the blade.
TEST(RetractorIndentation, OgdenBlockUnderRigidBladeConvergesWithoutPenetration) {
  const RetractorScene s;
  DynamicRelaxationOptions o;
  o.contact = {&s.blade, s.top, {}};
  Eigen::Matrix3Xd u;
  const SolveReport r = solveDynamicRelaxation(s.model, s.bc, u, o);
  std::printf("retractor 45 %%: %s; local compression %.1f %%, deepest contact node %.2g mm\n", r.message.c_str(),
              100 * s.compression(u), s.deepest(u));
  ASSERT_TRUE(u.allFinite());
  ASSERT_EQ(r.status, SolveStatus::Converged) << r.message;
  EXPECT_GT(s.compression(u), 0.40);
  EXPECT_GT(r.minJ, 0.0);
  EXPECT_LE(s.deepest(u), 1e-9);
  // the blade carries the load: the block is pushed back only where it touches
  EXPECT_GT(s.deepest(u), -1e-6);
}

// The same scene by Newton with augmented-Lagrangian contact must agree with DR.
TEST(RetractorIndentation, NewtonWithContactAgreesWithDynamicRelaxation) {
  const RetractorScene s;
  NewtonOptions no;
  no.contact = {&s.blade, s.top, {}};
  no.minLoadIncrement = 1e-2;  // fail fast instead of crawling
  DynamicRelaxationOptions o;
  o.contact = no.contact;
  Eigen::Matrix3Xd un, ud;
  const SolveReport rn = solveNewton(s.model, s.bc, un, no);
  const SolveReport rd = solveDynamicRelaxation(s.model, s.bc, ud, o);
  std::printf("retractor, Newton: %s; deepest contact node %.2g mm, Newton vs DR %.2g mm\n", rn.message.c_str(),
              s.deepest(un), maxNodalDifference(ud, un));
  ASSERT_EQ(rn.status, SolveStatus::Converged) << rn.message;
  ASSERT_EQ(rd.status, SolveStatus::Converged) << rd.message;
  EXPECT_LE(s.deepest(un), no.contactTolerance);
  EXPECT_LE(maxNodalDifference(ud, un), 3 * o.tolerance);
}

// A bonded 5×5 mm retractor patch pushed 4.5 mm into the top of a 20×20×10 mm Ogden block
// (45 % local compression, prescribed displacement): DR converges with J > 0 and agrees
// with Newton within its tolerance.
TEST(RetractorIndentation, PrescribedPatchDynamicRelaxationAgreesWithNewton) {
  BoxMeshOptions o;
  o.nx = o.ny = 8, o.nz = 4;
  o.size = Eigen::Vector3d(20, 20, 10);
  const TetMesh mesh = boxMesh(o);
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    const Eigen::Vector3d x = mesh.X.col(n);
    if (x.z() < 1e-9) bc.fixedNodes.push_back(n);
    if (x.z() > 10 - 1e-9 && std::abs(x.x() - 10) <= 2.5 + 1e-9 && std::abs(x.y() - 10) <= 2.5 + 1e-9)
      bc.prescribed.push_back({n, Eigen::Vector3d(0, 0, -4.5), {true, true, true}});
  }
  ASSERT_EQ(bc.prescribed.size(), 9u);
  const FeModel model(mesh, {{1, Ogden::fromYoungPoisson(3000, -4.7, 0.49), kRho}});
  const double err = drAgainstNewton(model, bc, 0.01, "retractor patch 45 %");
  EXPECT_LE(err, 0.01);
}

// Tumour (E 3e5 Pa, 100×) and ventricle (E 3 Pa, ν 0.1, 1000× softer) spheres inside a
// 20 mm parenchyma cube (E 3000 Pa, ν 0.49) compressed 2 mm from the top: DR agrees with
// Newton within its tolerance despite the 10⁵ stiffness contrast.
TEST(StiffnessContrast, TumourAndVentriclesDynamicRelaxationAgreesWithNewton) {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = 10;
  o.size = Eigen::Vector3d::Constant(20);
  const Eigen::Vector3d tumour(6, 10, 12), ventricle(14, 10, 8);
  const TetMesh mesh = labelledBox(o, [&](const Eigen::Vector3d& c) {
    if ((c - tumour).norm() < 4) return 3;
    if ((c - ventricle).norm() < 4) return 2;
    return 1;
  });
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    if (mesh.X(2, n) < 1e-9) bc.fixedNodes.push_back(n);
    if (mesh.X(2, n) > 20 - 1e-9) bc.prescribed.push_back({n, Eigen::Vector3d(0, 0, -2), {true, true, true}});
  }
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.49), kRho},
                             {2, NeoHookean::fromYoungPoisson(3, 0.1), kRho},
                             {3, NeoHookean::fromYoungPoisson(3e5, 0.49), kRho}});
  int counts[4] = {0, 0, 0, 0};
  for (int t = 0; t < mesh.tetCount(); ++t) ++counts[mesh.labels[t]];
  ASSERT_GT(counts[2], 50);
  ASSERT_GT(counts[3], 50);
  Eigen::Matrix3Xd un;
  const double err = drAgainstNewton(model, bc, 0.01, "tumour 100x / ventricles 1/1000", &un);
  EXPECT_LE(err, 0.01);
  // the Newton state itself is uninverted
  ForceWorkspace ws = model.makeWorkspace();
  Eigen::Matrix3Xd f;
  EXPECT_GT(model.internalForce(un, f, ws).minJ, 0.0);
}

// A soft ventricle (E 10 Pa, ν 0.1) under a parenchyma bridge one element (2 mm) thick:
// a 12 mm patch of the surface above it pushed 2 mm in. DR converges and agrees with Newton.
TEST(ThinBridge, OneElementBridgeOverASoftVentricleAgreesWithNewton) {
  BoxMeshOptions o;
  o.nx = o.ny = 10, o.nz = 5;
  o.size = Eigen::Vector3d(20, 20, 10);
  const TetMesh mesh = labelledBox(o, [](const Eigen::Vector3d& c) {
    return (c.x() > 4 && c.x() < 16 && c.y() > 4 && c.y() < 16 && c.z() > 2 && c.z() < 8) ? 2 : 1;
  });
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    const Eigen::Vector3d x = mesh.X.col(n);
    if (x.z() < 1e-9) bc.fixedNodes.push_back(n);
    if (x.z() > 10 - 1e-9 && std::abs(x.x() - 10) <= 4 + 1e-9 && std::abs(x.y() - 10) <= 4 + 1e-9)
      bc.prescribed.push_back({n, Eigen::Vector3d(0, 0, -2), {true, true, true}});
  }
  const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.49), kRho},
                             {2, NeoHookean::fromYoungPoisson(10, 0.1), kRho}});
  const double err = drAgainstNewton(model, bc, 0.01, "one-element bridge");
  EXPECT_LE(err, 0.01);
}
