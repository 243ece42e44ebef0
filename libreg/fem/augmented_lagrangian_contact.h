#pragma once
// Frictionless node-on-rigid-surface contact for Newton's method: penalty plus
// augmented-Lagrangian multipliers on a frozen active set.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "fem/contact.h"

namespace brainshift {

/// With g_i the signed distance of contact node i outside its level of the surface (normal
/// n_i = ∇g_i) and multiplier λ_i ≥ 0, an active node carries the normal force
///   p_i = λ_i + k g_i   along n_i,
/// i.e. the potential gains λ_i g_i + k g_i²/2 and the tangent gains k n_i n_iᵀ + p_i ∇²g_i.
/// The active set is frozen while Newton iterates (the inner problem is smooth, so Newton
/// converges quadratically instead of chattering as nodes enter and leave it) and updated,
/// with the multipliers, between converged Newton solves (updateMultipliers).
/// Displacements u are mm (3×nodeCount), forces µN, k µN/mm.
class AugmentedLagrangianContact {
 public:
  /// contact: the nodes and surface (no contact when contact.surface is null); X0: reference
  /// positions; penalty: k; tolerance: mm, the largest penetration, and largest gap of an
  /// active node, accepted at convergence; h: a typical element size, mm. Throws
  /// std::invalid_argument when contact.levels is neither empty nor one per node.
  AugmentedLagrangianContact(const ContactConstraint& contact, const Eigen::Matrix3Xd& X0, double penalty,
                             double tolerance, double h);

  int size() const { return nc_; }             ///< contact nodes (0 without a surface)
  int activeCount() const { return activeCount_; }  ///< nodes in the active set after the last updateMultipliers
  double penetration() const { return penetration_; }  ///< max g at the last updateMultipliers, mm
  int updates() const { return updates_; }     ///< multiplier updates so far

  /// Contact node k's query at displacement u.
  SurfaceQuery query(int k, const Eigen::Matrix3Xd& u) const;
  /// Normal force λ_k + k g_k of node k (negative while it pulls on the surface).
  double pressure(int k, const SurfaceQuery& q) const { return lambda_[k] + k_ * q.signedDistance; }
  /// Activates every node that touches the surface at u (g ≥ −tolerance): at the start, the
  /// nodes on the skull are in contact and the first solve needs them.
  void activateTouching(const Eigen::Matrix3Xd& u);

  /// f += p_i n_i on the active nodes at u.
  void addForces(const Eigen::Matrix3Xd& u, Eigen::Matrix3Xd& f) const;
  /// e += λ_i g_i + k g_i²/2 for each active node at u, in node order (µJ): the potential
  /// whose gradient addForces adds.
  void addEnergy(const Eigen::Matrix3Xd& u, double& e) const;
  /// Adds the Hessian blocks k n nᵀ + p ∇²g of the active nodes at u to the lower triangle K
  /// of the free-DOF tangent (freeOf: global DOF → free index, −1 if constrained; each node's
  /// 3×3 block must be in the pattern). ∇²g is RigidSurface::gapHessian (exact on a smoothed
  /// surface; central differences of the normal over 1e-2 h on a faceted one). P, when given,
  /// gets the curvature term's positive part only, so that a preconditioner stays SPD.
  void addHessian(const Eigen::Matrix3Xd& u, const std::vector<int>& freeOf, Eigen::SparseMatrix<double>& K,
                  Eigen::SparseMatrix<double>* P) const;
  /// Second-order correction of a Newton trial x = from + s δu on the active nodes: moving
  /// along the tangent plane changes the gap by O(|δu|²) on a curved surface; each node is put
  /// back to its linearly predicted gap g(from) + n·(x − from) along the distance gradient.
  /// (No-op on flat parts.)
  void followSurface(Eigen::Matrix3Xd& x, const Eigen::Matrix3Xd& from) const;

  /// After the predictor: nodes of u outside the surface (g > tolerance) are put onto it (their
  /// closest point) and activated. Returns false, having stopped at the first, when a node's
  /// move from uStart carried it more than half an element, g(uStart) + n·Δx > h/2, into the
  /// surface (the closest point may then lie beyond a thin obstacle). `projected`: some node
  /// was moved; `activated`: some node joined the active set.
  bool projectPredictor(Eigen::Matrix3Xd& u, const Eigen::Matrix3Xd& uStart, bool& projected, bool& activated);

  /// Outcome of updateMultipliers.
  struct Update {
    bool accepted = false;  ///< the active set is unchanged and max g, max gap ≤ tolerance
    bool changed = false;   ///< the active set changed
  };
  /// After a converged Newton solve: nodes with g > tolerance join the active set, active
  /// nodes with p < 0 leave it; unless accepted, λ_i ← p_i (0 off the set).
  Update updateMultipliers(const Eigen::Matrix3Xd& u);

  /// Multipliers and active set, to restore when a load step is cut back.
  struct State {
    std::vector<double> lambda;
    std::vector<char> active;
  };
  State state() const { return {lambda_, active_}; }
  void restore(const State& s);

 private:
  const ContactConstraint& contact_;
  const Eigen::Matrix3Xd& X0_;
  int nc_ = 0;
  double k_ = 0, tolerance_ = 0, h_ = 0;
  std::vector<double> lambda_;  // λ_i, µN
  std::vector<char> active_;
  double penetration_ = 0;
  int activeCount_ = 0;
  int updates_ = 0;
};

}  // namespace brainshift
