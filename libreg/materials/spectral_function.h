#pragma once
// Isotropic matrix functions of a symmetric positive definite tensor through its spectral
// decomposition, with derivatives that stay finite when eigenvalues coincide.
#include <Eigen/Core>
#include <array>

#include "materials/voigt.h"

namespace brainshift {

/// Eigen-decomposition A = Σ c_i n_i ⊗ n_i of a symmetric 3×3 tensor (iterative QL,
/// accurate also for (nearly) repeated eigenvalues).
struct Spectral {
  Eigen::Vector3d c;  ///< eigenvalues c_i
  Eigen::Matrix3d n;  ///< eigenvectors n_i as columns (orthonormal)
};
Spectral spectralDecomposition(const Eigen::Matrix3d& A);

/// (x^k − y^k)/(x − y) for x, y > 0, evaluated as y^(k−1) expm1(k r)/expm1(r),
/// r = ln(x/y), so that it tends smoothly to k y^(k−1) as x → y (no 0/0).
double powerDividedDifference(double x, double y, double k);

/// Derivative of the matrix function G(A) = Σ_i g(c_i) n_i ⊗ n_i (Daleckii–Krein):
///   dG = Σ_ij g[c_i, c_j] (n_iᵀ dA n_j) n_i ⊗ n_j,
/// returned as the symmetric fourth-order tensor 𝔾 = Σ_ij g[c_i, c_j] M_ij ⊗ M_ij in
/// Voigt form (dG = 𝔾 : dA), M_ij = sym(n_i ⊗ n_j); g1(i, j) holds g[c_i, c_j].
Matrix6d spectralDerivative(const Spectral& s, const Eigen::Matrix3d& g1);

}  // namespace brainshift
