#pragma once
// Lumped fictitious masses of dynamic relaxation: only the steady state matters, so the masses
// are chosen for the fastest stable iteration, not for the physics.
#include <Eigen/Core>
#include <vector>

#include "fem/boundary_conditions.h"
#include "fem/contact.h"
#include "fem/fe_model.h"

namespace brainshift {

/// Nodal masses m_i (g, one per node) built from per-element densities ρ_e scaled so that
/// λmax(M_e⁻¹K_e) ≤ 1 by FeModel::stiffnessBound, then floored:
///  - stiffness floor (optional): m_i ≥ s·max_c K_(i,c)(i,c) at rest (Jacobi scaling), s the
///    99th percentile of m_i / max_c K_ii over nodes with a free DOF, so that a few light
///    nodes do not set λmax;
///  - contact floor: raised per node by raiseForContact.
/// Heavier masses only lower λmax(M⁻¹K), so every floor keeps the bound λmax ≤ 1.
class FictitiousMasses {
 public:
  /// Densities from the element bound at u = 0 (filling `cache`).
  FictitiousMasses(const FeModel& model, const DofConstraints& dofs, bool stiffnessFloor, StiffnessBoundCache& cache);

  const Eigen::VectorXd& mass() const { return mass_; }        ///< m_i, g
  const Eigen::VectorXd& inverse() const { return invMass_; }  ///< 1/m_i
  bool stiffnessFloored() const { return floored_; }           ///< the stiffness floor is in use

  /// Densities again from the rigorous element bound at u (every element), masses rebuilt.
  void resetToBound(const Eigen::Matrix3Xd& u);
  /// ρ_e ← 1.2 need_e wherever need_e > ρ_e (need: the element bound at the current
  /// deformation); masses rebuilt if any changed. True when one did.
  bool raiseDensities(const Eigen::VectorXd& need);
  /// Contact floor: a contact node pressed with force p onto a surface whose tangential
  /// curvature is κ = λmax(P ∇²φ P) / |∇φ| (P the tangent projector) gains the sliding
  /// stiffness p κ, which λmax(M⁻¹K) does not include. Where p κ / m_i exceeds the step's
  /// margin above the estimate, margin·λmax, that node flips across the surface's crest every
  /// step (a bounded 2-cycle no back-off catches): its floor becomes 1.2 p κ / (margin λmax).
  /// f = f_int(u), s the load factor, freeMask the free DOFs, h the typical element size
  /// (mm). Masses rebuilt and true when a floor was raised.
  bool raiseForContact(const ContactConstraint& contact, const Eigen::Matrix3Xd& u, const Eigen::Matrix3Xd& f,
                       const Eigen::Matrix3Xd& load, const Eigen::Matrix3Xd& freeMask, double s, double lmax,
                       double margin, double h, int threads);

 private:
  void rebuild();

  const FeModel& model_;
  Eigen::MatrixXi nodes_;   // element connectivity, K × M (mesh order)
  Eigen::VectorXd volume_;  // reference element volumes
  Eigen::VectorXd rho_;     // element densities ρ_e (mesh order)
  Eigen::VectorXd floor_;   // stiffness floor (empty: none)
  Eigen::VectorXd contactFloor_;
  Eigen::VectorXd mass_, invMass_;
  bool floored_ = false;
};

}  // namespace brainshift
