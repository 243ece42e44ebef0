#pragma once
// Node sets of a tet mesh, chosen in the reference configuration (LPS, mm). Every function
// returns sorted, unique node ids, so sets combine with std::set_* algorithms.
#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "core/tet_mesh.h"

namespace brainshift {

using NodeSet = std::vector<int>;  ///< sorted, unique node ids

/// Nodes of the facets between labels a and b (either order; 0 = exterior).
NodeSet nodesOnInterface(const TetMesh& mesh, int a, int b);
/// Nodes of the exterior facets (outside label 0), whatever the label inside.
NodeSet exteriorNodes(const TetMesh& mesh);
/// Nodes of the tets carrying `label`.
NodeSet nodesOfLabel(const TetMesh& mesh, int label);
/// Nodes with lo ≤ X ≤ hi componentwise.
NodeSet nodesInBox(const TetMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
/// Nodes with |X − centre| ≤ radius.
NodeSet nodesInSphere(const TetMesh& mesh, const Eigen::Vector3d& centre, double radius);
/// Nodes on the side the normal points to: (X − point)·normal ≥ 0.
NodeSet nodesOnPlaneSide(const TetMesh& mesh, const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

NodeSet intersectNodes(const NodeSet& a, const NodeSet& b);
NodeSet uniteNodes(const NodeSet& a, const NodeSet& b);
NodeSet subtractNodes(const NodeSet& a, const NodeSet& b);

/// Prescribed displacements of individual nodes.
struct NodeDisplacements {
  std::vector<int> ids;     ///< node ids (unique)
  Eigen::Matrix3Xd u;       ///< 3×ids.size() displacement vectors, mm (LPS)
};

/// Reads a node-displacement file: one `id ux uy uz` per line (comma or whitespace
/// separated; `#` comments and one optional non-numeric header line allowed), LPS mm.
/// Throws InputError naming the file and line on bad syntax, a duplicate id, an id outside
/// [0, nodeCount) or a non-finite value.
NodeDisplacements readNodeDisplacements(const std::filesystem::path& path, int nodeCount);

}  // namespace brainshift
