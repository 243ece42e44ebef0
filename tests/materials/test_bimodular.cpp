#include <gtest/gtest.h>

#include "error_message.h"

#include <Eigen/Eigenvalues>

#include "core/error.h"
#include "fd_check.h"
#include "materials/bimodular.h"
#include "materials/uniaxial.h"

using namespace brainshift;
using namespace brainshift::test;

namespace {
// Seed moduli, near-incompressible (κ = 1e4 μ̄) so that uniaxial states are isochoric.
Bimodular seedNearlyIncompressible() { return Bimodular(600, 300, 4.5e6); }
Bimodular seedCompressible() { return Bimodular::fromYoungPoisson(1800, 900, 0.45); }

// F with principal log strains e (cos θ, cos(θ − 2π/3), cos(θ + 2π/3)): θ = 0 uniaxial
// extension, θ = π/2 pure shear, θ = π uniaxial compression (all isochoric).
// min over unit n of the smallest eigenvalue of Q_ik = A_iJkL n_J n_L,
// A_iJkL = δ_ik S_JL + F_iI F_kK ℂ_IJKL.
double minAcousticEigenvalue(const Eigen::Matrix3d& S, const Matrix6d& T, const Eigen::Matrix3d& F) {
  double A[3][3][3][3];
  for (int i = 0; i < 3; ++i)
    for (int J = 0; J < 3; ++J)
      for (int k = 0; k < 3; ++k)
        for (int L = 0; L < 3; ++L) {
          double v = i == k ? S(J, L) : 0.0;
          for (int I = 0; I < 3; ++I)
            for (int K = 0; K < 3; ++K) v += F(i, I) * F(k, K) * T(voigtIndex(I, J), voigtIndex(K, L));
          A[i][J][k][L] = v;
        }
  double worst = 1e300;
  const int n = 4000;
  for (int s = 0; s < n; ++s) {  // Fibonacci sphere
    const double th = std::acos(1 - 2 * (s + 0.5) / n), ph = s * 2.399963229728653;
    const Eigen::Vector3d N(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        for (int J = 0; J < 3; ++J)
          for (int L = 0; L < 3; ++L) Q(i, k) += A[i][J][k][L] * N[J] * N[L];
    worst = std::min(worst, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Q).eigenvalues()[0]);
  }
  return worst;
}

Eigen::Matrix3d modePath(double e, double theta) {
  const double t = 2 * M_PI / 3;
  return Eigen::Vector3d(std::exp(e * std::cos(theta)), std::exp(e * std::cos(theta - t)),
                         std::exp(e * std::cos(theta + t)))
      .asDiagonal();
}
}  // namespace

TEST(Bimodular, StressIsTwiceEnergyGradient) {
  for (const Bimodular& m : {seedCompressible(), Bimodular(300, 600, 2e4)})
    for (const auto& [name, F] : testDeformations()) {
      const Eigen::Matrix3d C = F.transpose() * F;
      const Eigen::Matrix3d Sfd = fdStress([&](const Eigen::Matrix3d& c) { return m.energy(c); }, C);
      // At isotropic states (d = 0) S is not differentiable: central differences err O(h).
      const bool isotropic = std::string(name) == "identity" || std::string(name) == "volumetric only";
      EXPECT_LT(relErr(m.stress(C), Sfd, 300), isotropic ? 2e-6 : 1e-7) << name;
    }
}

TEST(Bimodular, TangentIsStressDerivativeAwayFromTheReferenceState) {
  for (const Bimodular& m : {seedCompressible(), Bimodular(300, 600, 2e4)})
    for (const auto& [name, F] : testDeformations()) {
      if (std::string(name) == "identity" || std::string(name) == "volumetric only") continue;
      const Eigen::Matrix3d C = F.transpose() * F;
      const Matrix6d Tfd = fdTangent([&](const Eigen::Matrix3d& c) { return m.stress(c); }, C);
      const Matrix6d T = m.tangent(C);
      EXPECT_LT(relErr(T, Tfd, 300), 1e-6) << name;
      EXPECT_LT(relErr(T, Matrix6d(T.transpose()), 300), 1e-12) << name;
    }
}

// At F = I the stress is continuous but not differentiable (slopes differ in tension and
// compression), so the check there is along rays: S(I + 2hD)/h equals ℂ next to the
// origin on that ray applied to D (positive homogeneity), for several directions D.
TEST(Bimodular, OneSidedSlopesAtIdentityMatchTangentAlongRays) {
  const Bimodular m = seedCompressible();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_LT(m.stress(I).norm(), 1e-12);
  EXPECT_NEAR(m.energy(I), 0.0, 1e-14);
  std::vector<Eigen::Matrix3d> dirs;
  dirs.push_back(Eigen::Vector3d(1, -0.5, -0.5).asDiagonal());   // extension
  dirs.push_back(Eigen::Vector3d(-1, 0.5, 0.5).asDiagonal());    // compression
  dirs.push_back(Eigen::Vector3d(1, 0, -1).asDiagonal());        // pure shear
  Eigen::Matrix3d G;
  G << 0.3, 0.5, -0.2, 0.5, -0.1, 0.4, -0.2, 0.4, 0.6;
  dirs.push_back(G);
  const Eigen::DiagonalMatrix<double, 6> W(voigtWeights());
  for (const auto& D : dirs) {
    const double h = 1e-7;
    const Vector6d slope = toVoigt(m.stress(I + 2 * h * D)) / h;
    const Vector6d tangentOnRay = m.tangent(I + 2e-6 * D) * W * toVoigt(D);
    EXPECT_LT(relErr(slope, tangentOnRay, 300), 1e-4) << D;
  }
}

TEST(Bimodular, HotLoopPk1MatchesFS) {
  for (const Bimodular& m : {seedCompressible(), Bimodular(300, 600, 2e4)})
    for (const auto& [name, F] : testDeformations()) {
      const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> Fr = F;
      Eigen::Matrix<double, 3, 3, Eigen::RowMajor> P;
      m.pk1(Fr.data(), P.data());
      EXPECT_LT(relErr(Eigen::Matrix3d(P), Eigen::Matrix3d(F * m.stress(F.transpose() * F)), 300), 1e-11) << name;
    }
}

TEST(Bimodular, UniaxialIsSwitchedNeoHookeanSeedValues) {
  const Material m = seedNearlyIncompressible();
  // DESIGN.md §3: P = (E/3)(λ − λ⁻²): 152 Pa at 1.2, −458 Pa at 0.8
  EXPECT_NEAR(uniaxialStress(m, 1.2).nominalStress, 151.67, 0.5);
  EXPECT_NEAR(uniaxialStress(m, 0.8).nominalStress, -457.5, 1.0);
  for (double l = 0.6; l <= 1.4001; l += 0.05) {
    const double P = uniaxialStress(m, l).nominalStress, ref = bimodularUniaxial(1800, 900, l);
    if (std::abs(l - 1) > 1e-9) {
      EXPECT_NEAR(P / ref, 1.0, 1e-3) << "stretch " << l;
    }
  }
}

TEST(Bimodular, InitialSlopesAre1800InCompressionAnd900InExtension) {
  const Material m = seedNearlyIncompressible();
  const double h = 1e-5;
  const double slopeExt = uniaxialStress(m, 1 + h).nominalStress / h;
  const double slopeCmp = -uniaxialStress(m, 1 - h).nominalStress / h;
  EXPECT_NEAR(slopeExt, 900, 1.0);
  EXPECT_NEAR(slopeCmp, 1800, 1.0);
  std::printf("bi-modular initial slopes: compression %.1f Pa, extension %.1f Pa\n", slopeCmp, slopeExt);
}

// Sweeping the deformation mode from extension (θ = 0) through pure shear to compression
// (θ = π) at fixed magnitude, the stress is Lipschitz: halving the step halves the
// largest jump between neighbours (a switch would leave a jump that does not shrink).
TEST(Bimodular, StressIsContinuousAcrossTheModeSwitch) {
  const Bimodular m = seedCompressible();
  for (double e : {0.2, 1e-3}) {
    double maxJump[2];
    for (int pass = 0; pass < 2; ++pass) {
      const int n = 400 << pass;
      maxJump[pass] = 0;
      Eigen::Matrix3d prev = m.stress(Eigen::Matrix3d(modePath(e, 0)).transpose() * modePath(e, 0));
      for (int i = 1; i <= n; ++i) {
        const Eigen::Matrix3d F = modePath(e, M_PI * i / n);
        const Eigen::Matrix3d S = m.stress(F.transpose() * F);
        maxJump[pass] = std::max(maxJump[pass], (S - prev).cwiseAbs().maxCoeff());
        prev = S;
      }
    }
    EXPECT_NEAR(maxJump[0] / maxJump[1], 2.0, 0.1) << "strain " << e;
  }
}

// Strong ellipticity (material stability): the acoustic tensor Q(n) = A : (n ⊗ n),
// A = ∂P/∂F, is positive definite for all directions n, in every deformation mode up to
// log strain 0.5 — measured on the neo-Hookean scale it never drops below 5 % of μ_t.
TEST(Bimodular, StronglyEllipticInEveryModeUpToLargeStrain) {
  const Bimodular m = Bimodular::fromYoungPoisson(1800, 900, 0.49);
  double worst = 1e300;
  for (int i = 0; i <= 12; ++i)
    for (double e : {1e-3, 0.05, 0.2, 0.5}) {
      const Eigen::Matrix3d F = modePath(e, M_PI * i / 12);
      worst = std::min(worst, minAcousticEigenvalue(m.stress(F.transpose() * F), m.tangent(F.transpose() * F), F));
    }
  std::printf("bi-modular: smallest acoustic-tensor eigenvalue %.1f Pa (mu_t = %.1f Pa)\n", worst, m.muExtension);
  EXPECT_GT(worst, 0.05 * m.muExtension);
}

TEST(Bimodular, RejectsBadParametersNamingThem) {
  const auto msg = [](auto&& f) { return test::inputErrorMessage(f); };
  EXPECT_NE(msg([] { Bimodular::fromYoungPoisson(0, 900, 0.45); }).find("'E_compression'"), std::string::npos);
  EXPECT_NE(msg([] { Bimodular::fromYoungPoisson(1800, -1, 0.45); }).find("'E_extension'"), std::string::npos);
  EXPECT_NE(msg([] { Bimodular::fromYoungPoisson(1800, 900, 0.5); }).find("'nu'"), std::string::npos);
  EXPECT_NE(msg([] { Bimodular(3000, 900, 1e4); }).find("'mu_compression/mu_extension'"), std::string::npos);
}
