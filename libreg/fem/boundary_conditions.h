#pragma once
// Boundary conditions and loads of a static solve, and their per-DOF resolution.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "fem/fe_model.h"

namespace brainshift {

/// Displacement imposed on some components of one node (ramped from zero by the solver).
struct PrescribedDisplacement {
  int node = 0;                                    ///< node id
  Eigen::Vector3d u = Eigen::Vector3d::Zero();     ///< final displacement, mm
  std::array<bool, 3> active{true, true, true};    ///< which components are imposed
};

/// Point force on one node (ramped from zero by the solver).
struct NodalForce {
  int node = 0;                                ///< node id
  Eigen::Vector3d f = Eigen::Vector3d::Zero(); ///< final force, µN (= mN·1e-3; 1 N = 1e6 µN)
};

/// Constraints and loads. Node ids refer to the linear mesh (vertices); quadratic models
/// also accept midside ids (vertexCount() + edge). A midside node not given explicitly is
/// constrained in a component when both of its vertices are, with the mean of their
/// values (exact for linear boundary data).
struct BoundaryConditions {
  std::vector<int> fixedNodes;                     ///< all three components held at zero
  std::vector<PrescribedDisplacement> prescribed;  ///< imposed displacements
  std::vector<NodalForce> forces;                  ///< point loads
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  ///< acceleration of gravity, mm/s² (9810 = 1 g)
};

/// Per-DOF form of BoundaryConditions on all nodes of a model.
struct DofConstraints {
  Eigen::Array<bool, 3, Eigen::Dynamic> constrained;  ///< true where u is imposed
  Eigen::Matrix3Xd value;                             ///< imposed final displacement (0 where free), mm
  Eigen::Matrix3Xd load;                              ///< final external nodal load incl. gravity, µN
  std::vector<int> constrainedDofs;                   ///< flat indices 3·node + component
};

/// Validates and resolves. Throws InputError naming the problem: a node id out of range,
/// a node both fixed and prescribed or prescribed twice, a non-finite value, or no
/// constrained DOF at all (the static problem would have rigid-body modes).
DofConstraints resolveBoundaryConditions(const FeModel& model, const BoundaryConditions& bc);

/// Largest out-of-balance force component on the unconstrained DOFs, µN:
///   max_i |s · f_ext,i − f_int,i|  over i not constrained,
/// with s the load factor and fint the internal (plus contact) forces, 3×nodeCount.
double maxFreeResidual(const DofConstraints& dofs, double s, const Eigen::Matrix3Xd& fint);

}  // namespace brainshift
