#pragma once
// Displacements for nodes the mechanics does not reach (e.g. inside a fluid-filled cavity
// left out of the FE model), so the warp stays defined there.
#include <Eigen/Core>
#include <vector>

#include "core/tet_mesh.h"

namespace brainshift {

/// The tets t of `mesh` with keepTet[t], nodes renumbered compactly (facets rebuilt).
/// nodeOfSub[i] is the node of `mesh` behind node i of the result.
TetMesh subMesh(const TetMesh& mesh, const std::vector<bool>& keepTet, std::vector<int>& nodeOfSub);

/// Fills u at the nodes with known[i] == false by the harmonic extension of the known ones
/// over the tet edges (graph Laplacian, unit weights): for every unknown node i,
///   Σ_{j ~ i} (u_i − u_j) = 0,
/// a discrete mean-value property: every filled component lies within the range of the
/// known ones (maximum principle) and a translation of the known nodes is reproduced
/// exactly (a rotation only approximately: unit weights are not linearly precise). Unknown
/// nodes with no path to a known node get 0. One sparse Cholesky solve (Eigen).
void harmonicFill(const TetMesh& mesh, const std::vector<bool>& known, Eigen::Matrix3Xd& u);

}  // namespace brainshift
