#pragma once
// Smoothing of vector values sampled at scattered points (e.g. nodal displacements read off
// an intraop surface), with a length scale independent of the sampling density.
#include <Eigen/Core>

namespace brainshift {

/// Moving-least-squares smoothing: each value u_i is replaced by the value at X_i of the
/// affine function a + G (X − X_i) that best fits the neighbours' values in the weighted
/// least-squares sense,
///   min Σ_j w_ij |a + G (X_j − X_i) − u_j|²,   w_ij = exp(−|X_j − X_i|² / 2σ²),  |X_j − X_i| ≤ 3σ,
/// i.e. ũ_i = a. Affine fields are reproduced exactly (no shrinkage at the rim of a patch,
/// unlike a Gaussian average); noise on a length scale below σ is averaged out. Directions in
/// which the neighbours do not spread (points on a surface: its normal) are dropped from G
/// (pseudo-inverse). Points with no neighbour within 3σ keep their value. σ ≤ 0 returns u.
/// X, u: 3×n (mm and any unit). VTK static point locator for the neighbours.
Eigen::Matrix3Xd movingLeastSquares(const Eigen::Matrix3Xd& X, const Eigen::Matrix3Xd& u, double sigma);

}  // namespace brainshift
