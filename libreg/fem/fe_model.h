#pragma once
// A finite-element model: reference mesh + materials per region + element formulation,
// precomputed once (Total Lagrangian: every derivative is taken with respect to the
// reference configuration, so shape-function gradients and volumes are fixed).
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/tet_mesh.h"
#include "materials/material.h"

namespace brainshift {

/// Element formulation.
enum class TetFormulation {
  Linear,                  ///< 4-node tet, constant strain; locks as ν → 0.5
  NodalAveragedPressure,   ///< 4-node tet, volumetric response from the nodal-averaged J (per region)
  Quadratic,               ///< 10-node tet (midside nodes added), 4-point rule; the accuracy reference
  QuadraticMeanDilatation  ///< 10-node tet, volumetric response from the element's mean J (P2/P0)
};

/// Material of every tet carrying `label`.
struct RegionMaterial {
  int label = 1;             ///< mesh label
  Material material;         ///< constitutive model
  double density = 1.0e-3;   ///< ρ0, g/mm³ (1.0e-3 = 1000 kg/m³; see core/units.h)
};

/// Options of FeModel.
struct FeModelOptions {
  TetFormulation formulation = TetFormulation::NodalAveragedPressure;  ///< element formulation
  int threads = 0;  ///< OpenMP threads for element loops; 0 = automatic: one per 8000 tets, at least
                    ///< 1, at most omp_get_max_threads(); more than the hardware threads: clamped to
                    ///< them; above kMaxThreads (core/thread_count.h): InputError
};

/// Outcome of an internal-force evaluation.
struct ForceCheck {
  double minJ = 1.0;         ///< smallest J = det F over elements (quadrature points)
  int invertedElement = -1;  ///< mesh id of an element with J ≤ 0 or non-finite J; −1 if none
};

struct FeModelData;  // precomputed element data (fem/fe_model_data.h)

/// Preallocated buffers of internalForce() (one per solver; not shared between threads).
struct ForceWorkspace {
  std::vector<double> slotJ;            ///< nodal-averaged J per (node, region) slot
  std::vector<double> interfaceForce;   ///< 3·K per interface element
  std::vector<double> volume;           ///< current volume V0·J per element, kernel order (nodal averaging)
  std::vector<double> x;                ///< current positions X + u, 3 per node (nodal averaging)
};

/// Element bounds of the last stiffnessBound evaluation, kept for re-checks.
struct StiffnessBoundCache {
  /// Largest change of an entry of F (dimensionless) since a linear tet's last evaluation
  /// up to which it keeps its cached bound; beyond it the tet is re-evaluated. The kept
  /// bound lags the deformation by at most this change of F. Negative: every tet, every call.
  double tolerance = 0.03;
  std::vector<double> F;    ///< 9 per element (kernel order): F at the last evaluation; empty = none yet
  std::vector<double> bound;  ///< per element (kernel order): the bound evaluated there
};

/// Precomputed FE model. Cheap to copy (shares its immutable data).
/// Viscoelastic regions use their fully relaxed response (static solvers).
class FeModel {
 public:
  /// Throws InputError for a label with no material, a label given twice, a non-positive
  /// density or a tet with non-positive volume (naming the label or tet).
  FeModel(const TetMesh& mesh, const std::vector<RegionMaterial>& regions, const FeModelOptions& options = {});

  int nodeCount() const;                            ///< all nodes (vertices + midside nodes)
  int vertexCount() const;                          ///< nodes of the linear mesh
  int elementCount() const;                         ///< tets
  const Eigen::Matrix3Xd& referencePositions() const;  ///< 3×nodeCount, mm
  TetFormulation formulation() const;
  bool isQuadratic() const;
  /// For quadratic models: the two vertices of midside node vertexCount() + e (2×E).
  const Eigen::Matrix2Xi& edgeEnds() const;

  ForceWorkspace makeWorkspace() const;
  /// Internal nodal forces f = ∂Π/∂u (µN, 3×nodeCount) at displacement u (mm). Race-free,
  /// parallel, allocation-free; f is overwritten. A non-positive J is reported, not thrown.
  ForceCheck internalForce(const Eigen::Matrix3Xd& u, Eigen::Matrix3Xd& f, ForceWorkspace& ws) const;

  /// Diagonal of the tangent stiffness K = ∂f_int/∂u at u = 0, µN/mm (3×nodeCount; the
  /// unconstrained K, constrained DOFs included), per element in closed form:
  ///   K_(a,i)(a,i) = Σ_e V0 ∂N_a/∂X_J A_iJiL ∂N_a/∂X_L  (A = ∂P/∂F at F = I)
  /// plus, with nodal pressure averaging, Σ_s κ/(4V_s) (Σ_{e∋s} V0_e ∂N_a/∂X_i)², and with
  /// mean dilatation, κ V0 ḡ_(a,i)², ḡ = Σ_q w_q ∂N_a/∂X_i (A less κ I⊗I in both).
  Eigen::Matrix3Xd restStiffnessDiagonal() const;

  /// Total strain energy Π(u), µJ (= Pa·mm³); internalForce() is its exact gradient.
  double strainEnergy(const Eigen::Matrix3Xd& u) const;

  /// Consistent nodal loads of gravity g (mm/s²) on ρ0 per region, µN.
  Eigen::Matrix3Xd gravityLoad(const Eigen::Vector3d& g) const;
  /// Row-sum (linear) or HRZ (quadratic) lumped mass per node, g.
  Eigen::VectorXd lumpedMass() const;

  /// Explicit-stability bound per element (mesh order) at displacement u: β_e with
  /// λmax(M_e⁻¹ K_e) ≤ β_e / ρ_e, M_e the element's lumped mass at density ρ_e (Pa/mm²).
  /// With A = ∂P/∂F = κ cof F ⊗ cof F + A_r (the rank-one volumetric part split off),
  ///   xᵀK_e x ≤ V0 [κ Σ_a |cof F ∂N_a|²/m_a + ‖A_r‖_F λmax(Σ_a ∂N_a ∂N_aᵀ/m_a)] xᵀM_e x/(ρ V0)
  /// (Cauchy–Schwarz on the volumetric mode, which dominates for ν → 0.5; m_a the nodal
  /// mass fractions; summed over quadrature points). A_r by one-sided differences of P.
  /// `out` is resized to elementCount() if needed (no allocation otherwise).
  void stiffnessBound(const Eigen::Matrix3Xd& u, Eigen::VectorXd& out) const;
  /// As above, but a linear tet whose F moved by at most cache.tolerance (largest entry)
  /// since the cache last evaluated it keeps that bound: repeated checks then cost a
  /// deformation-gradient pass where little changed. The first call fills the cache.
  void stiffnessBound(const Eigen::Matrix3Xd& u, Eigen::VectorXd& out, StiffnessBoundCache& cache) const;
  /// Nodes of element e (mesh order): 4 or 10 ids.
  Eigen::VectorXi elementNodes(int e) const;
  /// Reference volume of element e, mm³.
  double elementVolume(int e) const;
  /// Reference centroid of element e (mean of its four vertices), mm.
  Eigen::Vector3d referenceCentroid(int e) const;
  /// Index into regions() of element e.
  int elementRegion(int e) const;
  const std::vector<RegionMaterial>& regions() const;

  const FeModelData& data() const { return *data_; }  ///< internals, for the solvers

 private:
  std::shared_ptr<const FeModelData> data_;
};

}  // namespace brainshift
