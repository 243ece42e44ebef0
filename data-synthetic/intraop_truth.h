#pragma once
// The ground-truth brain shift of a synthetic intraop case: a finite-deformation solve of
// a model richer than registration's (finer mesh, Ogden per label, tight tolerance) under
// the craniotomy load, skull contact and a small rigid motion (intraop_options.h).
#include <Eigen/Core>
#include <vector>

#include "core/image_grid.h"
#include "core/tet_mesh.h"
#include "fem/solve_report.h"
#include "intraop_options.h"

namespace brainshift {

/// The solved truth model.
struct TruthSolution {
  TetMesh mesh;                       ///< truth mesh of labels 1–4, reference (preop) configuration, LPS mm
  Eigen::Matrix3Xd u;                 ///< 3×N nodal displacements, mm (preop → intraop)
  SolveReport solve;                  ///< dynamic-relaxation report (status, iterations, error bound)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();     ///< craniotomy axis a (unit, outward)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();    ///< craniotomy centre c on the preop cortex, mm
  std::vector<int> cortexNodes;       ///< nodes driven by the craniotomy load
  std::vector<int> brainstemNodes;    ///< brainstem lower-end nodes given the rigid motion
  std::vector<int> contactNodes;      ///< exterior nodes in frictionless contact with the preop outline
  std::vector<int> exposedFacets;     ///< ids into mesh.facets of the exposed cortex (all three nodes driven)
  int skullSplitEdges = 0;            ///< non-manifold edges of the mesh exterior split for the contact surface (manifold_surface.h)
  double meshSeconds = 0;             ///< wall time of meshing, s
};

/// Rigid-motion displacement R (X − b) + b + t − X at each column of X (b = kPhantomBrainCentre).
Eigen::Matrix3Xd rigidMotionDisplacement(const RigidMotion& motion, const Eigen::Matrix3Xd& X);

/// Meshes labels 1–4 of `preopLabels`, sets up and solves the truth model:
///   materials  Ogden (α, ν per label; tumour stiffer, ventricles soft and compressible),
///              averaged-nodal-pressure linear tets;
///   cortex     u = rigid(X) − X − depth cos²(πρ/2r) a on the craniotomy nodes;
///   brainstem  u = rigid(X) − X on exterior brainstem nodes within brainstemEndMm of its lowest node;
///   skull      every other exterior node in frictionless contact with the mesh's own
///              exterior (the preop brain outline): it may slide or pull away, not bulge out;
///   solver     adaptive dynamic relaxation to toleranceMm.
/// Throws InputError (bad options, labels missing). A non-converged solve is reported in
/// `solve.status`, not thrown.
TruthSolution solveTruth(const LabelImage& preopLabels, const IntraopOptions& options);

}  // namespace brainshift
