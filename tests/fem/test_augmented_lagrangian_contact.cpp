#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <cmath>
#include <vector>

#include "core/rigid_surface.h"
#include "fem/augmented_lagrangian_contact.h"

using namespace brainshift;

namespace {
// Inside of a sphere of radius R about c (a skull): the gap g = |x − c| − R is positive outside.
struct Sphere final : RigidSurface {
  Eigen::Vector3d c;
  double R;
  Sphere(const Eigen::Vector3d& c_, double R_) : c(c_), R(R_) {}
  SurfaceQuery query(const Eigen::Vector3d& x) const override {
    const Eigen::Vector3d n = (x - c).normalized();
    return {c + R * n, n, (x - c).norm() - R};
  }
};

struct Scene {
  Sphere sphere{Eigen::Vector3d(1, -2, 3), 10.0};
  Eigen::Matrix3Xd X0;
  ContactConstraint contact;
  Scene() {
    // Three nodes: on the surface, 0.5 mm outside and 2 mm inside.
    X0.resize(3, 3);
    X0.col(0) = sphere.c + 10.0 * Eigen::Vector3d(1, 1, 0).normalized();
    X0.col(1) = sphere.c + 10.5 * Eigen::Vector3d(0, 1, 1).normalized();
    X0.col(2) = sphere.c + 8.0 * Eigen::Vector3d(1, 0, 0);
    contact.surface = &sphere;
    contact.nodes = {0, 1, 2};
  }
};

// The full symmetric matrix of a lower triangle.
Eigen::MatrixXd dense(const Eigen::SparseMatrix<double>& lower) {
  const Eigen::SparseMatrix<double> full = lower.selfadjointView<Eigen::Lower>();
  return Eigen::MatrixXd(full);
}

double potential(const AugmentedLagrangianContact& c, const Eigen::Matrix3Xd& u) {
  double e = 0;
  c.addEnergy(u, e);
  return e;
}
}  // namespace

TEST(AugmentedLagrangianContact, ActivatesTouchingNodesAndMovesMultipliers) {
  Scene s;
  AugmentedLagrangianContact c(s.contact, s.X0, 100.0, 1e-6, 1.0);
  const Eigen::Matrix3Xd u = Eigen::Matrix3Xd::Zero(3, 3);
  c.activateTouching(u);  // nodes 0 (on) and 1 (outside); node 2 is inside
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, 3);
  c.addForces(u, f);
  EXPECT_NEAR(f.col(0).norm(), 0.0, 1e-9);                    // g = 0, λ = 0
  EXPECT_NEAR(f.col(1).norm(), 100.0 * 0.5, 1e-9);             // k g
  EXPECT_NEAR(f.col(1).dot(c.query(1, u).normal), 50.0, 1e-9);  // along the outward normal
  EXPECT_EQ(f.col(2).norm(), 0.0);
  // Node 1 penetrates: not accepted; λ ← λ + k g.
  AugmentedLagrangianContact::Update up = c.updateMultipliers(u);
  EXPECT_FALSE(up.accepted);
  EXPECT_FALSE(up.changed);
  EXPECT_EQ(c.activeCount(), 2);
  EXPECT_NEAR(c.penetration(), 0.5, 1e-12);
  EXPECT_NEAR(c.pressure(1, c.query(1, u)), 100.0, 1e-9);  // λ = 50 plus k g = 50
  // Pulled 1 mm inside the surface, the multiplier would pull it back: the node leaves the set.
  Eigen::Matrix3Xd inside = u;
  inside.col(1) = (s.sphere.c - s.X0.col(1)).normalized() * 1.5;  // at 9 mm from the centre
  up = c.updateMultipliers(inside);
  EXPECT_TRUE(up.changed);
  EXPECT_EQ(c.activeCount(), 1);
  // Restoring a saved state brings back the multipliers and the set.
  AugmentedLagrangianContact d(s.contact, s.X0, 100.0, 1e-6, 1.0);
  d.activateTouching(u);
  const AugmentedLagrangianContact::State saved = d.state();
  d.updateMultipliers(u);
  d.restore(saved);
  EXPECT_NEAR(d.pressure(1, d.query(1, u)), 50.0, 1e-9);
}

// The forces are the gradient of the potential, the Hessian blocks the derivative of the
// forces (on the curved sphere: its curvature term p ∇²g included), by central differences.
TEST(AugmentedLagrangianContact, ForcesAndHessianAreDerivativesOfThePotential) {
  Scene s;
  AugmentedLagrangianContact c(s.contact, s.X0, 100.0, 1e-6, 1.0);
  Eigen::Matrix3Xd u = Eigen::Matrix3Xd::Zero(3, 3);
  c.activateTouching(u);
  c.updateMultipliers(u);  // λ_1 = 50: both terms of the pressure are non-zero
  u.col(0) << 0.1, -0.05, 0.2;
  u.col(1) << -0.1, 0.3, 0.05;
  Eigen::Matrix3Xd f = Eigen::Matrix3Xd::Zero(3, 3);
  c.addForces(u, f);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a) {
      Eigen::Matrix3Xd up = u, um = u;
      up(a, i) += h;
      um(a, i) -= h;
      EXPECT_NEAR(f(a, i), (potential(c, up) - potential(c, um)) / (2 * h), 1e-5) << "node " << i << " dof " << a;
    }
  // Free DOFs: all 9; K starts as the identity pattern of 3×3 node blocks (lower triangle).
  std::vector<int> freeOf(9);
  for (int i = 0; i < 9; ++i) freeOf[i] = i;
  std::vector<Eigen::Triplet<double>> t;
  for (int n = 0; n < 3; ++n)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b <= a; ++b) t.emplace_back(3 * n + a, 3 * n + b, 0.0);
  Eigen::SparseMatrix<double> K(9, 9), P(9, 9);
  K.setFromTriplets(t.begin(), t.end());
  P = K;
  c.addHessian(u, freeOf, K, &P);
  const Eigen::MatrixXd Kd = dense(K);
  const double hf = 1e-5;
  for (int n = 0; n < 2; ++n)
    for (int b = 0; b < 3; ++b) {
      Eigen::Matrix3Xd up = u, um = u;
      up(b, n) += hf;
      um(b, n) -= hf;
      Eigen::Matrix3Xd fp = Eigen::Matrix3Xd::Zero(3, 3), fm = fp;
      c.addForces(up, fp);
      c.addForces(um, fm);
      const Eigen::Vector3d dfdx = (fp.col(n) - fm.col(n)) / (2 * hf);
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(Kd(3 * n + a, 3 * n + b), dfdx[a], 1e-3) << "node " << n << " (" << a << ", " << b << ")";
    }
  // P keeps the positive part of the curvature only: P − K is positive semi-definite.
  const Eigen::MatrixXd Pd = dense(P);
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Pd - Kd).eigenvalues().minCoeff(), -1e-9);
  EXPECT_EQ((Kd.block<3, 3>(6, 6).norm()), 0.0);  // node 2 is not active
}

// A tangential Newton step on a curved surface changes the gap by |Δs|²/2R; followSurface
// puts the node back to its linearly predicted gap.
TEST(AugmentedLagrangianContact, FollowSurfaceRestoresThePredictedGap) {
  Scene s;
  AugmentedLagrangianContact c(s.contact, s.X0, 100.0, 1e-6, 1.0);
  const Eigen::Matrix3Xd from = Eigen::Matrix3Xd::Zero(3, 3);
  c.activateTouching(from);
  Eigen::Matrix3Xd x = from;
  const Eigen::Vector3d n0 = c.query(0, from).normal;
  const Eigen::Vector3d tangent = n0.cross(Eigen::Vector3d::UnitZ()).normalized();
  x.col(0) = 2.0 * tangent;  // slides 2 mm along the tangent plane: gap +0.2 mm on R = 10
  EXPECT_NEAR(c.query(0, x).signedDistance, std::sqrt(100.0 + 4.0) - 10.0, 1e-12);
  c.followSurface(x, from);
  EXPECT_NEAR(c.query(0, x).signedDistance, 0.0, 1e-12);  // predicted: g(from) + n·Δx = 0
}

// The predictor's projection: a node carried outside goes onto the surface and joins the set;
// one carried more than half an element deep stops it.
TEST(AugmentedLagrangianContact, PredictorProjectionAndItsDepthLimit) {
  Scene s;
  s.contact.nodes = {2};  // the node 2 mm inside
  AugmentedLagrangianContact c(s.contact, s.X0, 100.0, 1e-6, 1.0);
  const Eigen::Matrix3Xd start = Eigen::Matrix3Xd::Zero(3, 3);
  Eigen::Matrix3Xd u = start;
  const Eigen::Vector3d out = (s.X0.col(2) - s.sphere.c).normalized();
  u.col(2) = 2.3 * out;  // from 8 mm to 10.3 mm: 0.3 mm outside, moved 2.3 mm
  bool projected = false, activated = false;
  EXPECT_TRUE(c.projectPredictor(u, start, projected, activated));  // g(start) + n·Δx = −2 + 2.3 ≤ h/2
  EXPECT_TRUE(projected);
  EXPECT_TRUE(activated);
  EXPECT_NEAR(c.query(0, u).signedDistance, 0.0, 1e-12);
  Eigen::Matrix3Xd deep = start;
  deep.col(2) = 2.8 * out;  // 0.8 mm outside: more than half of h = 1 mm
  EXPECT_FALSE(c.projectPredictor(deep, start, projected, activated));
}
