#include <gtest/gtest.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <cmath>
#include <string>
#include <vector>

#include "fem/sparse_cholesky.h"

using namespace brainshift;

namespace {
// Lower triangle of the n×n 1-D Laplacian plus `shift` on the diagonal (SPD for shift > −λmin).
Eigen::SparseMatrix<double> laplacian(int n, double shift) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.0 + shift);
    if (i + 1 < n) t.emplace_back(i + 1, i, -1.0);
  }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(t.begin(), t.end());
  return K;
}
Eigen::VectorXd times(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& x) {
  return lower.selfadjointView<Eigen::Lower>() * x;
}
}  // namespace

TEST(SparseCholesky, SolvesAnSpdSystem) {
  const Eigen::SparseMatrix<double> K = laplacian(200, 0.01);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(200, -1.0, 2.0);
  SparseCholesky c(1);
  ASSERT_TRUE(c.factorize(K, false));
  const Eigen::VectorXd x = c.solve(b);
  EXPECT_LT((times(K, x) - b).norm(), 1e-10 * b.norm());
  EXPECT_EQ(c.shifts(), 0);
  EXPECT_FALSE(c.outOfMemory());
#ifdef BRAINSHIFT_HAVE_CHOLMOD
  // The prediction is the factor's values: at least one per non-zero of L (a bidiagonal here).
  EXPECT_GE(c.factorBytes(), 8.0 * (2 * 200 - 1));
  EXPECT_GT(c.flops(), 0);
  EXPECT_EQ(c.factorThreads(), 1);
  EXPECT_EQ(std::string(c.name()).find("LDLT"), std::string::npos);
#endif
}

#ifdef BRAINSHIFT_HAVE_CHOLMOD
// An indefinite K whose shifted K + σ diag|K| is positive definite: the solve is that of the
// shifted matrix, a descent direction (bᵀx > 0).
TEST(SparseCholesky, ShiftsAMildlyIndefiniteMatrix) {
  Eigen::SparseMatrix<double> K(2, 2);
  std::vector<Eigen::Triplet<double>> t = {{0, 0, 1.0}, {1, 0, 1.0005}, {1, 1, 1.0}};  // eigenvalues 2.0005, −0.0005
  K.setFromTriplets(t.begin(), t.end());
  SparseCholesky c(1);
  ASSERT_TRUE(c.factorize(K, false));
  EXPECT_EQ(c.shifts(), 1);
  const Eigen::VectorXd b = Eigen::Vector2d(1.0, -0.5);
  const Eigen::VectorXd x = c.solve(b);
  Eigen::SparseMatrix<double> Ks = K;
  Ks.coeffRef(0, 0) *= 1.001;  // σ = 1e-3, the first shift, makes it positive definite
  Ks.coeffRef(1, 1) *= 1.001;
  EXPECT_LT((times(Ks, x) - b).norm(), 1e-9);
  EXPECT_GT(b.dot(x), 0);
}

// A strongly indefinite K: no shift up to σ = 1 helps; refused unless indefinite factors are
// allowed, then LDLᵀ of K itself (exact), kept until preferCholesky.
TEST(SparseCholesky, FallsBackToLdltOnlyWhenAllowed) {
  Eigen::SparseMatrix<double> K(2, 2);
  std::vector<Eigen::Triplet<double>> t = {{0, 0, 2.0}, {1, 1, -3.0}};
  K.setFromTriplets(t.begin(), t.end());
  SparseCholesky c(1);
  EXPECT_FALSE(c.factorize(K, false));
  ASSERT_TRUE(c.factorize(K, true));
  const Eigen::VectorXd x = c.solve(Eigen::Vector2d(1.0, 1.0));
  EXPECT_NEAR(x[0], 0.5, 1e-14);
  EXPECT_NEAR(x[1], -1.0 / 3.0, 1e-14);
  EXPECT_NE(std::string(c.name()).find("SimplicialLDLT fallback"), std::string::npos);
  // Positive definite again after preferCholesky: Cholesky is used (and solves it).
  c.preferCholesky();
  Eigen::SparseMatrix<double> Kp(2, 2);
  std::vector<Eigen::Triplet<double>> tp = {{0, 0, 2.0}, {1, 1, 3.0}};
  Kp.setFromTriplets(tp.begin(), tp.end());
  ASSERT_TRUE(c.factorize(Kp, false));
  EXPECT_NEAR(c.solve(Eigen::Vector2d(1.0, 1.0))[1], 1.0 / 3.0, 1e-14);
}
#endif

// As a preconditioner of conjugate gradients, the factor of K itself makes CG exact in one
// iteration; the factor of a nearby SPD matrix P still converges to K's answer.
TEST(SparseCholesky, PreconditionsConjugateGradients) {
  const Eigen::SparseMatrix<double> K = laplacian(100, 0.001), P = laplacian(100, 0.01);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(100);
  SparseCholesky factor(1);
  ASSERT_TRUE(factor.factorize(P, false));
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower, FactorPreconditioner> cg;
  cg.preconditioner().factor = &factor;
  cg.setTolerance(1e-12);
  cg.compute(K);
  const Eigen::VectorXd x = cg.solve(b);
  EXPECT_LT((times(K, x) - b).norm(), 1e-10 * b.norm());
  EXPECT_LT(cg.iterations(), 60);  // unpreconditioned CG needs ~100 on this spectrum
  SparseCholesky exact(1);
  ASSERT_TRUE(exact.factorize(K, false));
  cg.preconditioner().factor = &exact;
  cg.compute(K);
  const Eigen::VectorXd xe = cg.solve(b);
  EXPECT_LT((times(K, xe) - b).norm(), 1e-8 * b.norm());
  EXPECT_LE(cg.iterations(), 1);
}
