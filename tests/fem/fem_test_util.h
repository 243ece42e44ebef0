#pragma once
// Shared helpers of the FE tests: meshes, materials, affine fields.
#include <Eigen/Core>
#include <vector>

#include "fem/box_mesh.h"
#include "fem/fe_model.h"

namespace brainshift::test {

inline std::vector<TetFormulation> allFormulations() {
  return {TetFormulation::Linear, TetFormulation::NodalAveragedPressure, TetFormulation::Quadratic,
          TetFormulation::QuadraticMeanDilatation};
}

inline const char* formulationName(TetFormulation f) {
  switch (f) {
    case TetFormulation::Linear: return "linear";
    case TetFormulation::NodalAveragedPressure: return "nodal-averaged pressure";
    case TetFormulation::Quadratic: return "quadratic";
    case TetFormulation::QuadraticMeanDilatation: return "quadratic mean dilatation";
  }
  return "?";
}

/// Every finite-strain model (ν = 0.45 so that volumetric and deviatoric parts both matter).
inline std::vector<Material> finiteStrainMaterials() {
  return {NeoHookean::fromYoungPoisson(3000, 0.45), Bimodular::fromYoungPoisson(1800, 900, 0.45),
          Ogden::fromYoungPoisson(1200, -4.7, 0.45), Ogden({{300, 2.0}, {100, -3.0}}, 5000),
          OgdenViscoelastic::seedBrain(0.45)};
}

/// Jittered unit-spacing box [0, n·h]^3.
inline TetMesh jitteredBox(int n, double h = 2.0, double jitter = 0.18, int seed = 3) {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = n;
  o.size = Eigen::Vector3d::Constant(n * h);
  o.jitter = jitter;
  o.seed = seed;
  return boxMesh(o);
}

/// u(X) = (A − I) X for every node of the model.
inline Eigen::Matrix3Xd affineField(const FeModel& m, const Eigen::Matrix3d& A) {
  return (A - Eigen::Matrix3d::Identity()) * m.referencePositions();
}

/// Nodes of the model on the box boundary [lo, hi]^3.
inline std::vector<bool> onBoundary(const FeModel& m, double lo, double hi) {
  std::vector<bool> b(static_cast<std::size_t>(m.nodeCount()));
  for (int n = 0; n < m.nodeCount(); ++n) {
    const auto x = m.referencePositions().col(n);
    b[n] = (x.array() < lo + 1e-9).any() || (x.array() > hi - 1e-9).any();
  }
  return b;
}

}  // namespace brainshift::test
