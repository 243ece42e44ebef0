#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <memory>

#include "core/rigid_surface.h"
#include "fem/contact.h"
#include "fem/dynamic_relaxation.h"
#include "fem/newton_solver.h"
#include "fem_test_util.h"

using namespace brainshift;
using namespace brainshift::test;

namespace {
// Half-space boundary through c with outward unit normal n (the body stays on the −n side).
struct Plane final : RigidSurface {
  Eigen::Vector3d c, n;
  Plane(const Eigen::Vector3d& c_, const Eigen::Vector3d& n_) : c(c_), n(n_.normalized()) {}
  SurfaceQuery query(const Eigen::Vector3d& x) const override {
    const double d = (x - c).dot(n);
    return {x - d * n, n, d};
  }
};
}  // namespace

TEST(Contact, ProjectsCrossedNodesAndRemovesOutwardMomentum) {
  const Plane p(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -1));  // allowed: z ≥ 0
  Eigen::Matrix3Xd X(3, 2), u(3, 2), du(3, 2);
  X << 0, 1, 0, 0, 1, 1;
  u << 0.2, 0, 0.1, 0, -1.5, -0.5;  // node 0 moved from z = 0.3 to −0.5 (crossed), node 1 to 0.5
  du << 0.1, 0.1, 0, 0, -0.8, -0.3;
  const ContactConstraint c{&p, {0, 1}, {}};
  EXPECT_EQ(enforceContact(c, X, u, du, 1), 1);
  EXPECT_NEAR(X(2, 0) + u(2, 0), 0.0, 1e-15);   // back on the plane
  EXPECT_NEAR(u(0, 0), 0.2, 1e-15);             // tangential position kept
  EXPECT_NEAR(du(2, 0), 0.0, 1e-15);            // no motion into the surface left
  EXPECT_NEAR(du(0, 0), 0.1, 1e-15);            // sliding kept
  EXPECT_NEAR(u(2, 1), -0.5, 1e-15);            // untouched
}

// A block pushed onto a tilted frictionless rigid plane by a bonded top plate (1 mm along
// the plane normal), and its reference: the unrotated block on rollers u_z = 0 at z = 0,
// solved by Newton and rotated.
struct TiltedPlaneScene {
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  TetMesh mesh = jitteredBox(3, 10.0 / 3), rotated;
  std::vector<int> bottom;   // nodes on the plane
  Eigen::Matrix3Xd uRollers;  // R × the roller solution
  BoundaryConditions bc;      // the rotated top plate
  Plane plane{Eigen::Vector3d::Zero(), -R.col(2)};
  std::unique_ptr<FeModel> model;

  TiltedPlaneScene() {
    const Material mat = NeoHookean::fromYoungPoisson(3000, 0.45);
    BoundaryConditions ref;
    for (int n = 0; n < mesh.nodeCount(); ++n) {
      const Eigen::Vector3d x = mesh.X.col(n);
      if (x.z() < 1e-9) {
        ref.prescribed.push_back({n, Eigen::Vector3d::Zero(), {false, false, true}});
        bottom.push_back(n);
      }
      if (x.z() > 10 - 1e-9) {
        ref.prescribed.push_back({n, Eigen::Vector3d(0, 0, -1), {true, true, true}});
        bc.prescribed.push_back({n, R * Eigen::Vector3d(0, 0, -1), {true, true, true}});
      }
    }
    const FeModel model0(mesh, {{1, mat, 1e-3}});
    Eigen::Matrix3Xd u0;
    EXPECT_TRUE(solveNewton(model0, ref, u0).converged());
    uRollers = R * u0;
    rotated = mesh;
    rotated.X = R * mesh.X;
    model = std::make_unique<FeModel>(rotated, std::vector<RegionMaterial>{{1, mat, 1e-3}});
  }
  // Smallest signed height of a deformed node above the plane, mm.
  double lowest(const Eigen::Matrix3Xd& u) const {
    double h = 1e9;
    for (int i = 0; i < model->nodeCount(); ++i) h = std::min(h, R.col(2).dot(rotated.X.col(i) + u.col(i)));
    return h;
  }
};

// Dynamic relaxation with contact equals the rotated roller solution: nodes slide freely
// and none crosses the plane.
TEST(Contact, FrictionlessPlaneEqualsRollerSupport) {
  const TiltedPlaneScene s;
  DynamicRelaxationOptions opt;
  opt.tolerance = 1e-4;
  opt.contact = {&s.plane, s.bottom, {}};
  Eigen::Matrix3Xd u;
  const SolveReport rep = solveDynamicRelaxation(*s.model, s.bc, u, opt);
  ASSERT_EQ(rep.status, SolveStatus::Converged) << rep.message;
  const double err = (u - s.uRollers).colwise().norm().maxCoeff();
  std::printf("contact vs rollers: max nodal difference %.2e mm, lowest node %.1e mm\n", err, s.lowest(u));
  EXPECT_LT(err, 1e-3);
  EXPECT_GT(s.lowest(u), -1e-12);
}

// The same scene solved by Newton with augmented-Lagrangian contact: equal to the rotated
// roller solution and to dynamic relaxation within DR's tolerance.
TEST(Contact, NewtonFrictionlessPlaneEqualsRollerSupportAndDynamicRelaxation) {
  const TiltedPlaneScene s;
  NewtonOptions no;
  no.contact = {&s.plane, s.bottom, {}};
  Eigen::Matrix3Xd un;
  const SolveReport rn = solveNewton(*s.model, s.bc, un, no);
  ASSERT_EQ(rn.status, SolveStatus::Converged) << rn.message;
  DynamicRelaxationOptions dro;
  dro.tolerance = 1e-4;
  dro.contact = {&s.plane, s.bottom, {}};
  Eigen::Matrix3Xd ud;
  ASSERT_TRUE(solveDynamicRelaxation(*s.model, s.bc, ud, dro).converged());
  const double errRollers = (un - s.uRollers).colwise().norm().maxCoeff();
  const double errDR = (un - ud).colwise().norm().maxCoeff();
  std::printf("Newton contact vs rollers %.2e mm, vs DR %.2e mm, lowest node %.1e mm\n%s\n", errRollers, errDR,
              s.lowest(un), rn.message.c_str());
  EXPECT_LT(errRollers, 1e-6);
  EXPECT_LT(errDR, dro.tolerance);
  EXPECT_GT(s.lowest(un), -no.contactTolerance);
}
