#pragma once
// Sparse symmetric factorisation for Newton's corrections K δu = r: Cholesky (CHOLMOD when
// available) with diagonal shifts and an LDLᵀ fallback, CHOLMOD's prediction of the
// factor's size, and the adapter that makes such a factor a conjugate-gradient
// preconditioner.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace brainshift {

/// Factorises a sequence of symmetric matrices of one sparsity pattern, given as their lower
/// triangles (column-major, compressed); the symbolic analysis is done once.
class SparseCholesky {
 public:
  /// threads: OpenMP (and so OpenMP-BLAS) threads of the numeric factorisation; 0 = one below
  /// kThreadedFactorFlops per factorisation, all above.
  explicit SparseCholesky(int threads);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Flops per factorisation above which the automatic thread count uses every thread.
  static constexpr double kThreadedFactorFlops = 1e12;

  /// Symbolic analysis of K's pattern (the first call only): CHOLMOD's fill-reducing ordering
  /// and its prediction of the factor. Returns the bytes of the factor's numeric values (a
  /// lower bound of what factorising allocates): NaN without CHOLMOD, +inf when the analysis
  /// itself ran out of memory (then outOfMemory()).
  double analyze(const Eigen::SparseMatrix<double>& K);

  /// Factorises K: Cholesky; where K is not positive definite, Cholesky of K + σ diag|K| for
  /// σ = 1e-3, 1e-2, 0.1, 1 (a descent direction for a line search); as a last resort, if
  /// allowIndefinite, LDLᵀ of K itself, kept for later calls until preferCholesky(). False
  /// when none succeeded or memory ran out (outOfMemory()).
  bool factorize(const Eigen::SparseMatrix<double>& K, bool allowIndefinite);
  /// Solves with the last successful factorisation.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  /// Tries Cholesky again at the next factorize (K may be positive definite at a new load step).
  void preferCholesky();

  double flops() const;        ///< CHOLMOD's flops per factorisation (NaN before analyze / without CHOLMOD)
  double factorBytes() const;  ///< the prediction of analyze()
  bool outOfMemory() const;    ///< CHOLMOD ran out of memory (analysis or factorisation): the factor is unusable
  int factorThreads() const;   ///< threads of the last factorisation (0: none yet)
  int shifts() const;          ///< factorisations that needed a diagonal shift
  const char* name() const;    ///< the method(s) used, e.g. "CHOLMOD supernodal LLT + SimplicialLDLT fallback"

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Eigen's CG preconditioner interface over a factorisation made elsewhere: CG iterates with K
/// and applies P⁻¹ from `factor` (of P, not of the matrix CG iterates with). Not owned.
struct FactorPreconditioner {
  const SparseCholesky* factor = nullptr;
  FactorPreconditioner() = default;
  template <typename M>
  explicit FactorPreconditioner(const M&) {}
  template <typename M>
  FactorPreconditioner& analyzePattern(const M&) { return *this; }
  template <typename M>
  FactorPreconditioner& factorize(const M&) { return *this; }
  template <typename M>
  FactorPreconditioner& compute(const M&) { return *this; }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return factor->solve(b); }
  Eigen::ComputationInfo info() const { return Eigen::Success; }
};

}  // namespace brainshift
