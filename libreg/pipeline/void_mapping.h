#pragma once
// Registration with void labels (e.g. ventricles as empty space): the mechanics runs on the
// solid tets only; node ids are mapped both ways and the voids' inner nodes follow their
// walls by harmonic extension.
#include <set>
#include <vector>

#include "core/image_grid.h"
#include "core/tet_mesh.h"
#include "fem/boundary_conditions.h"

namespace brainshift {

/// The solid part of a mesh and its node maps.
struct SolidPart {
  TetMesh solid;             ///< tets of the non-void labels, nodes renumbered
  std::vector<int> fullOf;   ///< solid node → mesh node
  std::vector<int> solidOf;  ///< mesh node → solid node; −1 for nodes only voids use
};

/// Splits off the tets whose label is in `voids`.
SolidPart solidPart(const TetMesh& mesh, const std::set<Label>& voids);

/// Renumbers fixed, prescribed and contact nodes into the solid's ids, dropping those only
/// voids use. Returns how many prescribed nodes were dropped.
int mapToSolid(const SolidPart& part, BoundaryConditions& bc, std::vector<int>& contactNodes);

/// Displacements of every mesh node from the solid's: the voids' inner nodes by harmonic
/// extension of their walls (mesh/harmonic_fill.h).
Eigen::Matrix3Xd fillVoids(const TetMesh& mesh, const SolidPart& part, const Eigen::Matrix3Xd& uSolid);

}  // namespace brainshift
