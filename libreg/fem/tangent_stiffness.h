#pragma once
// Consistent tangent stiffness K = ∂f_int/∂u (material + geometric) on the free DOFs,
// with a sparsity pattern built once.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "fem/boundary_conditions.h"
#include "fem/fe_model.h"

namespace brainshift {

/// Assembles K_ff, the block of the tangent on the free (unconstrained) DOFs, lower
/// triangle only (for Cholesky). Element contributions per formulation:
///   linear/quadratic:       Σ_q w_q V0 G_qᵀ A_q G_q,   A = ∂P/∂F = δ_ik S_JL + F_iI F_kK ℂ_IJKL
///   nodal-averaged pressure: V0 Gᵀ[A − κ cof F⊗cof F + κ(J̄ − J) ∂cof F/∂F]G per element
///                            + Σ_slots κ/(4V_s) g_s g_sᵀ,  g_s = Σ_{e∋s} V0_e ∇_u J_e
///   quadratic mean dilat.:   Σ_q w V0 G_qᵀ[A_q − κ cof⊗cof + κ(J̄ − J_q) ∂cof/∂F]G_q + κ V0 ḡ ḡᵀ,
///                            ḡ = Σ_q w ∇_u J_q
/// (each the exact Hessian of FeModel::strainEnergy).
class TangentStiffness {
 public:
  /// How the nodal-averaged pressure's slot term g_s g_sᵀ enters (other formulations: no effect).
  enum class SlotCoupling {
    Exact,          ///< the exact Hessian: couples each slot's whole patch (two rings of nodes)
    ElementLumped,  ///< only its element-diagonal blocks, Σ_{e∋s} V0_e² ∇J_e ∇J_eᵀ: the
                    ///< element pattern (one ring), for preconditioning (positive definite
                    ///< near rest with the body held; the solver shifts it where it is not)
  };
  TangentStiffness(const FeModel& model, const DofConstraints& dofs, SlotCoupling coupling = SlotCoupling::Exact);

  int freeCount() const { return nFree_; }
  /// Free-DOF index of global DOF 3·node + component, −1 if constrained.
  const std::vector<int>& freeIndex() const { return freeOf_; }
  /// Assembles K_ff at displacement u (linear tets: the schedule's parts in parallel, their
  /// interface serially; quadratic: serial).
  void assemble(const Eigen::Matrix3Xd& u);
  /// Lower triangle of K_ff (column-major, compressed; pattern fixed after construction).
  const Eigen::SparseMatrix<double>& matrix() const { return K_; }

 private:
  void add(int r, int c, double v);
  template <int K>
  void addElement(const int* nodes, const Eigen::Matrix<double, 3 * K, 3 * K>& Ke);

  const FeModel& model_;
  SlotCoupling coupling_;
  std::vector<int> freeOf_;
  int nFree_ = 0;
  Eigen::SparseMatrix<double> K_;
  int parts_ = 1;                             // parallel parts (the element schedule's)
  std::vector<std::vector<int>> partSlots_;   // averaged pressure: slots whose patch is one part's
  std::vector<int> crossSlots_;               // the other slots (split between threads by column)
};

}  // namespace brainshift
