#pragma once
// The labelled tetrahedral mesh: plain arrays, shared by meshing, the FE solver and IO.
#include <Eigen/Core>

namespace brainshift {

/// Linear tetrahedral mesh in the reference configuration (LPS, mm).
/// Tets are positively oriented: (X1−X0)·((X2−X0)×(X3−X0)) > 0.
struct TetMesh {
  Eigen::Matrix3Xd X;              ///< 3×N reference node positions, mm (LPS)
  Eigen::Matrix4Xi tets;           ///< 4×M node ids per tet
  Eigen::VectorXi labels;          ///< M labels, one per tet (labelmap value)
  Eigen::Matrix3Xi facets;         ///< 3×F boundary/interface triangles, normal points from labels(0) side to labels(1) side
  Eigen::Matrix2Xi facetLabels;    ///< 2×F (inside label, outside label); 0 = exterior

  int nodeCount() const { return static_cast<int>(X.cols()); }
  int tetCount() const { return static_cast<int>(tets.cols()); }
};

/// Signed volume of tet t (positive for a correctly oriented tet), mm³.
double tetVolume(const TetMesh& mesh, int t);

/// Rebuilds mesh.facets/facetLabels: every tet face on the exterior or between two
/// different labels, oriented outward from the tet that owns it (labels(0) = that tet's
/// label). Interface faces appear once, owned by the tet with the smaller label.
void computeBoundaryFacets(TetMesh& mesh);

/// Renumbers the nodes along a Morton curve of their positions (core/morton.h), so that
/// nodes close in space get close ids; tets and facets follow, geometry, labels and element
/// order are unchanged. The meshers call it on every mesh they return.
void sortNodesSpatially(TetMesh& mesh);

}  // namespace brainshift
