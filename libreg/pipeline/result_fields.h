#pragma once
// Per-tet kinematics and stress of a solved state, for the result .vtu.
#include <Eigen/Core>
#include <vector>

#include "core/tet_mesh.h"
#include "pipeline/scene.h"

namespace brainshift {

/// Constant-per-tet fields of a displacement u on the linear mesh. Symmetric tensors are
/// stored in VTK's 6-component order XX, YY, ZZ, XY, YZ, XZ.
struct TetResultFields {
  Eigen::VectorXd J;                          ///< J = det F
  Eigen::Matrix<double, 6, Eigen::Dynamic> green;   ///< Green–Lagrange strain E = ½(FᵀF − I)
  Eigen::Matrix<double, 6, Eigen::Dynamic> cauchy;  ///< Cauchy stress σ = J⁻¹ P Fᵀ, Pa
};

/// F = I + Σ_a u_a ⊗ ∂N_a/∂X per tet, then E and σ = J⁻¹ P(F) Fᵀ from the tet's material
/// (the element's own F; viscoelastic materials report their relaxed response).
/// Throws InputError if a tet's label has no material.
TetResultFields computeTetFields(const TetMesh& mesh, const Eigen::Matrix3Xd& u,
                                 const std::vector<SceneMaterial>& materials);

}  // namespace brainshift
