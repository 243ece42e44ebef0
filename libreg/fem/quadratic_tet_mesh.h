#pragma once
// 10-node (quadratic) tetrahedral mesh obtained from any linear mesh by adding a node at
// the midpoint of every edge (straight-sided elements).
#include <Eigen/Core>

#include "core/tet_mesh.h"

namespace brainshift {

/// Quadratic tet mesh: nodes 0 … N−1 are the linear mesh's vertices (same ids), nodes
/// N … N+E−1 the edge midpoints.
struct QuadraticTetMesh {
  Eigen::Matrix3Xd X;                           ///< 3×(N+E) reference positions, mm
  Eigen::Matrix<int, 10, Eigen::Dynamic> tets;  ///< 4 vertices, then midsides of kTetEdge (tet_shape.h)
  Eigen::VectorXi labels;                       ///< M labels (as the linear mesh)
  Eigen::Matrix2Xi edgeEnds;                    ///< 2×E: vertices of midside node N + e
  int vertexCount = 0;                          ///< N

  int nodeCount() const { return static_cast<int>(X.cols()); }
  int tetCount() const { return static_cast<int>(tets.cols()); }
};

/// Adds one midside node per edge of `mesh` (deterministic numbering).
QuadraticTetMesh makeQuadratic(const TetMesh& mesh);

}  // namespace brainshift
