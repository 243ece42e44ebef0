#pragma once
// A box under uniaxial stress along z, free to contract laterally: bottom face u_z = 0,
// corner (0,0,0) fixed, corner (L,0,0) held in y and z (no rigid motion), top face
// u_z = (λ − 1) L. The exact solution is homogeneous: F = diag(l, l, λ).
#include <vector>

#include "fem/boundary_conditions.h"
#include "fem/box_mesh.h"
#include "fem/fe_model.h"

namespace brainshift::test {

struct UniaxialBlock {
  TetMesh mesh;
  BoundaryConditions bc;
  std::vector<int> top;  ///< vertex ids on z = L
  double L = 0;
};

inline UniaxialBlock uniaxialBlock(int cells, double L, double stretch, double jitter = 0.15) {
  UniaxialBlock b;
  b.L = L;
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = cells;
  o.size = Eigen::Vector3d::Constant(L);
  o.jitter = jitter;
  b.mesh = boxMesh(o);
  for (int n = 0; n < b.mesh.nodeCount(); ++n) {
    const Eigen::Vector3d x = b.mesh.X.col(n);
    const bool bottom = x.z() < 1e-9, top = x.z() > L - 1e-9;
    const bool origin = x.norm() < 1e-9, xCorner = bottom && std::abs(x.x() - L) < 1e-9 && x.y() < 1e-9;
    PrescribedDisplacement p;
    p.node = n;
    if (origin) {
      p.active = {true, true, true};
    } else if (xCorner) {
      p.active = {false, true, true};
    } else if (bottom) {
      p.active = {false, false, true};
    } else if (top) {
      p.active = {false, false, true};
      p.u.z() = (stretch - 1) * L;
      b.top.push_back(n);
    } else {
      continue;
    }
    b.bc.prescribed.push_back(p);
  }
  return b;
}

/// Nominal axial stress P_zz = (Σ_top f_int,z) / L², Pa.
inline double topNominalStress(const FeModel& model, const UniaxialBlock& b, const Eigen::Matrix3Xd& u) {
  ForceWorkspace ws = model.makeWorkspace();
  Eigen::Matrix3Xd f;
  model.internalForce(u, f, ws);
  double F = 0;
  // all nodes on the top face, midside nodes included
  for (int n = 0; n < model.nodeCount(); ++n)
    if (model.referencePositions()(2, n) > b.L - 1e-9) F += f(2, n);
  return F / (b.L * b.L);
}

}  // namespace brainshift::test
