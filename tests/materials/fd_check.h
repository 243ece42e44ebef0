#pragma once
// Finite-difference checks shared by the material tests:
//   S = 2 ∂W/∂C   and   ℂ = 2 ∂S/∂C (= ∂S/∂E),   by central differences in C.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <vector>

#include "materials/voigt.h"

namespace brainshift::test {

/// Unit symmetric direction of Voigt slot b (ones at (i,j) and (j,i)).
inline Eigen::Matrix3d unitSym(int b) {
  Eigen::Matrix3d U = Eigen::Matrix3d::Zero();
  const int i = kVoigtPair[b][0], j = kVoigtPair[b][1];
  U(i, j) = 1;
  U(j, i) = 1;
  return U;
}

/// 2 ∂W/∂C by central differences (relative step h).
inline Eigen::Matrix3d fdStress(const std::function<double(const Eigen::Matrix3d&)>& W, const Eigen::Matrix3d& C,
                                double h = 1e-6) {
  Eigen::Matrix3d S;
  for (int b = 0; b < 6; ++b) {
    const Eigen::Matrix3d U = unitSym(b);
    const double d = (W(C + h * U) - W(C - h * U)) / (2 * h);  // ∂W/∂C : U
    const int i = kVoigtPair[b][0], j = kVoigtPair[b][1];
    S(i, j) = S(j, i) = (i == j) ? 2 * d : d;
  }
  return S;
}

/// ℂ = 2 ∂S/∂C in Voigt form by central differences.
inline Matrix6d fdTangent(const std::function<Eigen::Matrix3d(const Eigen::Matrix3d&)>& S, const Eigen::Matrix3d& C,
                          double h = 1e-6) {
  Matrix6d T;
  const Vector6d w = voigtWeights();
  for (int b = 0; b < 6; ++b) {
    const Eigen::Matrix3d U = unitSym(b);
    const Eigen::Matrix3d dS = (S(C + h * U) - S(C - h * U)) / (2 * h);  // ∂S/∂C : U = ½ ℂ : U
    T.col(b) = 2 * toVoigt(dS) / w[b];
  }
  return T;
}

/// Deformation gradients covering the regular and the degenerate cases: F = I, two equal
/// principal stretches (uniaxial), nearly equal stretches, pure shear, a general
/// stretch-plus-rotation and a strong compression.
inline std::vector<std::pair<const char*, Eigen::Matrix3d>> testDeformations() {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(-1.1, Eigen::Vector3d(-2, 1, 0.5).normalized()).toRotationMatrix();
  Eigen::Matrix3d G;
  G << 1.15, 0.12, -0.05, 0.08, 0.92, 0.1, -0.07, 0.03, 1.04;
  std::vector<std::pair<const char*, Eigen::Matrix3d>> out;
  out.emplace_back("identity", Eigen::Matrix3d::Identity());
  out.emplace_back("uniaxial tension, two equal stretches",
                   R * Eigen::Vector3d(1.3, 1 / std::sqrt(1.3), 1 / std::sqrt(1.3)).asDiagonal() * Q);
  out.emplace_back("uniaxial compression, two equal stretches",
                   Eigen::Vector3d(0.75, 1.12, 1.12).asDiagonal() * Eigen::Matrix3d(R));
  out.emplace_back("nearly equal stretches", Q * Eigen::Vector3d(1.2, 0.9, 0.9 + 1e-9).asDiagonal());
  out.emplace_back("pure shear", Eigen::Vector3d(1.25, 1.0, 0.8).asDiagonal() * Eigen::Matrix3d(Q));
  out.emplace_back("general", R * G);
  out.emplace_back("strong compression", Eigen::Vector3d(0.55, 1.2, 1.35).asDiagonal() * Eigen::Matrix3d(Q));
  out.emplace_back("volumetric only", 1.03 * Eigen::Matrix3d(R));
  return out;
}

/// max |A − B| / max(max |B|, floor)
template <class A, class B>
double relErr(const A& a, const B& b, double floor = 1.0) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(b.cwiseAbs().maxCoeff(), floor);
}

}  // namespace brainshift::test
