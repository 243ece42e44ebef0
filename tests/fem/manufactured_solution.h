#pragma once
// A smooth finite-strain manufactured solution on the box [0, L]³ for convergence
// studies: u* is prescribed on the boundary, the body force b = −Div P(I + ∇u*) (by
// central differences of the material's P in X) is applied as consistent nodal loads,
// and the L2 error of the discrete solution is measured with a degree-5 rule.
#include <Eigen/Core>
#include <cmath>

#include "fem/boundary_conditions.h"
#include "fem/fe_model.h"
#include "fem/tet_shape.h"
#include "materials/material.h"
#include "tet_quadrature5.h"

namespace brainshift::test {

struct ManufacturedSolution {
  double a = 0.5, L = 10;  // amplitude and box size, mm
  Eigen::Vector3d u(const Eigen::Vector3d& X) const {
    const double k = M_PI / L;
    return a * Eigen::Vector3d(std::sin(k * X.y()) * std::cos(0.5 * k * X.z()),
                               std::sin(k * X.z()) * std::cos(0.5 * k * X.x()),
                               std::sin(k * X.x()) * std::cos(0.5 * k * X.y()));
  }
  Eigen::Matrix3d grad(const Eigen::Vector3d& X) const {
    const double k = M_PI / L;
    Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
    G(0, 1) = a * k * std::cos(k * X.y()) * std::cos(0.5 * k * X.z());
    G(0, 2) = -a * 0.5 * k * std::sin(k * X.y()) * std::sin(0.5 * k * X.z());
    G(1, 2) = a * k * std::cos(k * X.z()) * std::cos(0.5 * k * X.x());
    G(1, 0) = -a * 0.5 * k * std::sin(k * X.z()) * std::sin(0.5 * k * X.x());
    G(2, 0) = a * k * std::cos(k * X.x()) * std::cos(0.5 * k * X.y());
    G(2, 1) = -a * 0.5 * k * std::sin(k * X.x()) * std::sin(0.5 * k * X.y());
    return G;
  }
  /// b = −Div P, by central differences of P(X) (step 1e-4 L).
  Eigen::Vector3d bodyForce(const Material& m, const Eigen::Vector3d& X) const {
    const double h = 1e-4 * L;
    Eigen::Vector3d div = Eigen::Vector3d::Zero();
    for (int J = 0; J < 3; ++J) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(J);
      const Eigen::Matrix3d Pp = firstPiola(m, Eigen::Matrix3d::Identity() + grad(X + e));
      const Eigen::Matrix3d Pm = firstPiola(m, Eigen::Matrix3d::Identity() + grad(X - e));
      div += (Pp.col(J) - Pm.col(J)) / (2 * h);
    }
    return -div;
  }
};

/// Shape function values of element e of the model at barycentric L (4 or 10 values).
inline Eigen::VectorXd shapeValues(const FeModel& model, const Eigen::Vector4d& L) {
  if (model.isQuadratic()) return quadraticShape(L);
  return L;
}

/// Reference position of barycentric point L of element e (straight-sided tets).
inline Eigen::Vector3d pointOf(const FeModel& model, int e, const Eigen::Vector4d& L) {
  const Eigen::VectorXi n = model.elementNodes(e);
  Eigen::Vector3d X = Eigen::Vector3d::Zero();
  for (int a = 0; a < 4; ++a) X += L[a] * model.referencePositions().col(n[a]);
  return X;
}

/// Boundary conditions of the manufactured problem: u* on every boundary node (midside
/// nodes included), consistent body-force loads everywhere.
inline BoundaryConditions manufacturedProblem(const FeModel& model, const Material& mat, const ManufacturedSolution& s) {
  BoundaryConditions bc;
  const Eigen::Matrix3Xd& X = model.referencePositions();
  for (int n = 0; n < model.nodeCount(); ++n) {
    const Eigen::Vector3d x = X.col(n);
    if ((x.array() < 1e-9).any() || (x.array() > s.L - 1e-9).any()) bc.prescribed.push_back({n, s.u(x), {true, true, true}});
  }
  Eigen::Matrix3Xd load = Eigen::Matrix3Xd::Zero(3, model.nodeCount());
  const auto quad = tetQuadrature14();
  for (int e = 0; e < model.elementCount(); ++e) {
    const Eigen::VectorXi n = model.elementNodes(e);
    const double V = model.elementVolume(e);
    for (const auto& q : quad) {
      const Eigen::Vector3d b = s.bodyForce(mat, pointOf(model, e, q.L));
      const Eigen::VectorXd N = shapeValues(model, q.L);
      for (int a = 0; a < n.size(); ++a) load.col(n[a]) += q.w * V * N[a] * b;
    }
  }
  for (int n = 0; n < model.nodeCount(); ++n) bc.forces.push_back({n, load.col(n)});
  return bc;
}

/// ‖u_h − u*‖_L2 / ‖u*‖_L2.
inline double relativeL2Error(const FeModel& model, const Eigen::Matrix3Xd& uh, const ManufacturedSolution& s) {
  const auto quad = tetQuadrature14();
  double err = 0, ref = 0;
  for (int e = 0; e < model.elementCount(); ++e) {
    const Eigen::VectorXi n = model.elementNodes(e);
    const double V = model.elementVolume(e);
    for (const auto& q : quad) {
      const Eigen::VectorXd N = shapeValues(model, q.L);
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      for (int a = 0; a < n.size(); ++a) u += N[a] * uh.col(n[a]);
      const Eigen::Vector3d ex = s.u(pointOf(model, e, q.L));
      err += q.w * V * (u - ex).squaredNorm();
      ref += q.w * V * ex.squaredNorm();
    }
  }
  return std::sqrt(err / ref);
}

}  // namespace brainshift::test
