#pragma once
// Internal: precomputed element data of an FeModel, in kernel order (struct of arrays).
// Only the fem layer includes this header.
#include <Eigen/Core>
#include <array>
#include <variant>
#include <vector>

#include "fem/element_schedule.h"
#include "fem/fe_model.h"

namespace brainshift {

/// Models the element kernels evaluate (viscoelastic regions become their relaxed Ogden).
using KernelMaterial = std::variant<LinearElastic, NeoHookean, Bimodular, Ogden>;

struct KernelRegion {
  int label = 0;
  KernelMaterial material;
  double density = 0;  ///< g/mm³
  double kappa = 0;    ///< bulk modulus used by pressure averaging (0 for linear elastic)
};

/// Linear tets, kernel order. ∂N_a/∂X for a = 1..3 are the rows of Dm⁻¹,
/// Dm = [X1−X0, X2−X0, X3−X0]; ∂N_0 = −Σ ∂N_a.
struct LinearTetData {
  std::array<std::vector<int>, 4> node;    ///< node ids per corner
  std::array<std::vector<double>, 9> B;    ///< B[3(a−1)+J][k] = ∂N_a/∂X_J, a = 1..3
  std::vector<double> V0;                  ///< reference volume, mm³
  std::array<std::vector<int>, 4> slot;    ///< (node, region) slot per corner (nodal averaging)
};

/// Shape-function gradients of kernel slot k (row a = ∂N_a/∂X, ∂N_0 = −Σ_{a≥1} ∂N_a).
inline Eigen::Matrix<double, 4, 3> linearGradients(const LinearTetData& g, int k) {
  Eigen::Matrix<double, 4, 3> D;
  for (int a = 0; a < 3; ++a)
    for (int J = 0; J < 3; ++J) D(a + 1, J) = g.B[3 * a + J][k];
  D.row(0) = -D.bottomRows<3>().colwise().sum();
  return D;
}

/// Quadratic tets, kernel order.
struct QuadraticTetData {
  std::vector<std::array<int, 10>> node;                        ///< node ids
  std::vector<std::array<Eigen::Matrix<double, 10, 3>, 4>> dN;  ///< ∂N/∂X at the 4 quadrature points
  std::vector<double> V0;                                       ///< reference volume, mm³
};

struct FeModelData {
  TetFormulation formulation = TetFormulation::Linear;
  int threads = 1;
  Eigen::Matrix3Xd X;              ///< all nodes, reference, mm
  int vertexCount = 0;
  Eigen::Matrix2Xi edgeEnds;       ///< quadratic: vertices of each midside node
  std::vector<RegionMaterial> regionsIn;  ///< as given
  std::vector<KernelRegion> regions;      ///< as evaluated
  Eigen::VectorXi elementRegion;   ///< mesh order
  ElementSchedule schedule;        ///< kernel order ↔ mesh order, parallel phases
  std::vector<int> kernelOf;       ///< mesh element → kernel slot
  LinearTetData lin;
  QuadraticTetData quad;
  int slotCount = 0;               ///< nodal averaging: (node, region) pairs
  std::vector<double> slotVolume;  ///< Σ V0 of the slot's elements, mm³
  std::vector<int> slotNode;       ///< node of each slot
  std::vector<int> slotStart;      ///< CSR row starts into slotElement (slotCount + 1)
  std::vector<int> slotElement;    ///< kernel indices of the elements of each (node, region) slot
  std::vector<double> lmaxS;       ///< kernel order × quadrature point: λmax(Σ_a ∂N_a ∂N_aᵀ / m_a)

  bool quadratic() const {
    return formulation == TetFormulation::Quadratic || formulation == TetFormulation::QuadraticMeanDilatation;
  }
  int elementCount() const { return static_cast<int>(schedule.order.size()); }
  int nodeCount() const { return static_cast<int>(X.cols()); }
};

/// Runs one element pass inside `omp parallel`: body(range, buffered) for the thread's
/// private ranges (buffered = false: add into the nodal array) and interface ranges
/// (buffered = true: write to the interface buffer), then a barrier, then
/// gather(row) for this thread's share of the CSR rows of the interface nodes.
template <class Body, class Gather>
void runElementPass(const ElementSchedule& s, int thread, int nthreads, Body&& body, Gather&& gather) {
  for (int p = thread; p < s.threads; p += nthreads) {
    for (const auto& r : s.privateRanges[p]) body(r, false);
    for (const auto& r : s.interfaceRanges[p]) body(r, true);
  }
#pragma omp barrier
  const int rows = static_cast<int>(s.gatherNode.size());
#pragma omp for schedule(static)
  for (int i = 0; i < rows; ++i) gather(i);
}

}  // namespace brainshift
