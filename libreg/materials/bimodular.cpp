#include "materials/bimodular.h"

#include <Eigen/LU>
#include <algorithm>

#include "materials/isochoric_split.h"
#include "materials/parameter_check.h"

namespace brainshift {

namespace {
constexpr const char* kName = "bi-modular";
constexpr double kLode = 2.598076211353316;  // 3√3/2
constexpr double kMaxRatio = 2.2;            // convexity limit of the quadratic M(ξ)

// Mode of C̄ (unconstrained symmetric argument): Lode parameter of d = dev(C̄ − C̄⁻¹).
struct Mode {
  Eigen::Matrix3d Cbinv;  // C̄⁻¹
  Eigen::Matrix3d d;      // dev T, T = C̄ − C̄⁻¹
  double J2 = 0, J3 = 0;
  double xi = 0;          // Lode parameter
  Eigen::Matrix3d HT;     // ∂ξ/∂T
  Eigen::Matrix3d H;      // ∂ξ/∂C̄ = H_T + C̄⁻¹ H_T C̄⁻¹
  bool aniso = false;
  double beta = 0;        // Ī₁ − 3, evaluated without cancellation (det C̄ = 1)
};

Eigen::Matrix3d dev(const Eigen::Matrix3d& A) { return A - A.trace() / 3.0 * Eigen::Matrix3d::Identity(); }

// ∂ξ/∂T at d (traceless), see the header.
Eigen::Matrix3d lodeGradient(const Eigen::Matrix3d& d, double J2, double J3) {
  return kLode * std::pow(J2, -1.5) * (dev(d * d) - 1.5 * J3 / J2 * d);
}

Mode modeOf(const Eigen::Matrix3d& Cbar) {
  Mode m;
  const double a = Cbar.trace() / 3.0;
  const Eigen::Matrix3d D = Cbar - a * Eigen::Matrix3d::Identity();
  const double J2D = 0.5 * (D.array() * D.array()).sum();
  m.beta = 3.0 * (a * J2D - D.determinant()) / (a * a + a + 1.0);
  m.Cbinv = Cbar.inverse();
  m.d = dev(Cbar - m.Cbinv);
  m.J2 = 0.5 * (m.d.array() * m.d.array()).sum();
  m.J3 = m.d.determinant();
  m.aniso = m.J2 > Bimodular::kIsotropicJ2;
  m.HT.setZero();
  m.H.setZero();
  if (m.aniso) {
    m.xi = kLode * m.J3 * std::pow(m.J2, -1.5);
    m.HT = lodeGradient(m.d, m.J2, m.J3);
    m.H = m.HT + m.Cbinv * m.HT * m.Cbinv;
  }
  return m;
}

// δH_T for a perturbation δT of T.
Eigen::Matrix3d deltaHT(const Mode& m, const Eigen::Matrix3d& deltaT) {
  const Eigen::Matrix3d dd = dev(deltaT);
  const Eigen::Matrix3d d2 = m.d * m.d;
  const double dJ2 = (m.d.array() * dd.array()).sum();
  const double dJ3 = (d2.array() * dd.array()).sum();
  const Eigen::Matrix3d G = dev(d2) - 1.5 * m.J3 / m.J2 * m.d;
  const Eigen::Matrix3d dG =
      dev(m.d * dd + dd * m.d) - 1.5 / m.J2 * (dJ3 - m.J3 * dJ2 / m.J2) * m.d - 1.5 * m.J3 / m.J2 * dd;
  return kLode * (-1.5 * std::pow(m.J2, -2.5) * dJ2 * G + std::pow(m.J2, -1.5) * dG);
}

// δH for a symmetric perturbation δ of C̄.
Eigen::Matrix3d deltaH(const Mode& m, const Eigen::Matrix3d& delta) {
  const Eigen::Matrix3d dCbinv = -m.Cbinv * delta * m.Cbinv;
  const Eigen::Matrix3d dHT = deltaHT(m, delta - dCbinv);
  return dHT + m.Cbinv * dHT * m.Cbinv + dCbinv * m.HT * m.Cbinv + m.Cbinv * m.HT * dCbinv;
}
}  // namespace

Bimodular::Bimodular(double muC, double muT, double kappa_)
    : muCompression(muC), muExtension(muT), kappa(kappa_) {
  detail::requirePositive(kName, "mu_compression", muCompression);
  detail::requirePositive(kName, "mu_extension", muExtension);
  detail::requirePositive(kName, "kappa", kappa);
  const double ratio = std::max(muCompression / muExtension, muExtension / muCompression);
  if (ratio > kMaxRatio)
    detail::badParameter(kName, "mu_compression/mu_extension", muCompression / muExtension,
                         "must lie in [1/2.2, 2.2] (outside it the 3-D energy loses convexity)");
}

Bimodular Bimodular::fromYoungPoisson(double Ec, double Et, double nu) {
  detail::requirePositive(kName, "E_compression", Ec);
  detail::requirePositive(kName, "E_extension", Et);
  detail::requirePoisson(kName, nu);
  return Bimodular(detail::shearModulus(Ec, nu), detail::shearModulus(Et, nu),
                   detail::bulkModulus(0.5 * (Ec + Et), nu));
}

double Bimodular::modeModulus(double xi) const {
  const double mbar = 0.5 * (muExtension + muCompression), b = 0.5 * (muExtension - muCompression);
  const double c = -std::abs(muCompression - muExtension) / 16.0;
  return mbar + b * xi + c * (xi * xi - 1.0);
}

double Bimodular::energy(const Eigen::Matrix3d& C) const {
  const SplitKinematics k = splitKinematics(C);
  const Mode m = modeOf(k.Cbar);
  return 0.5 * modeModulus(m.xi) * m.beta + volumetricEnergy(k.J, kappa);
}

Eigen::Matrix3d Bimodular::stress(const Eigen::Matrix3d& C) const {
  const SplitKinematics k = splitKinematics(C);
  const Mode m = modeOf(k.Cbar);
  const double b = 0.5 * (muExtension - muCompression), c = -std::abs(muCompression - muExtension) / 16.0;
  const double Mp = b + 2.0 * c * m.xi;
  const Eigen::Matrix3d Sbar = modeModulus(m.xi) * Eigen::Matrix3d::Identity() + m.beta * Mp * m.H;
  return splitStress(k, Sbar, kappa);
}

Matrix6d Bimodular::tangent(const Eigen::Matrix3d& C) const {
  const SplitKinematics k = splitKinematics(C);
  const Mode m = modeOf(k.Cbar);
  const double b = 0.5 * (muExtension - muCompression), c = -std::abs(muCompression - muExtension) / 16.0;
  const double M = modeModulus(m.xi), Mp = b + 2.0 * c * m.xi, Mpp = 2.0 * c;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Sbar = M * I + m.beta * Mp * m.H;
  Matrix6d CCbar = Matrix6d::Zero();
  if (m.aniso) {
    // ℂ̄ : δ = 2 [M′ (H:δ) I + M′ tr(δ) H + (Ī₁−3) M″ (H:δ) H + (Ī₁−3) M′ δH]
    const Vector6d w = voigtWeights();
    for (int bcol = 0; bcol < 6; ++bcol) {
      Eigen::Matrix3d U = Eigen::Matrix3d::Zero();
      const int i = kVoigtPair[bcol][0], j = kVoigtPair[bcol][1];
      U(i, j) = 1;
      U(j, i) = 1;
      const double Hd = (m.H.array() * U.array()).sum();
      const Eigen::Matrix3d col =
          2.0 * (Mp * Hd * I + Mp * U.trace() * m.H + m.beta * Mpp * Hd * m.H + m.beta * Mp * deltaH(m, U));
      CCbar.col(bcol) = toVoigt(col) / w[bcol];
    }
    CCbar = 0.5 * (CCbar + CCbar.transpose()).eval();  // exact Hessian: symmetric up to rounding
  }
  return isochoricTangent(k, Sbar, CCbar, isochoricStress(k, Sbar)) + volumetricTangent(k, kappa);
}

}  // namespace brainshift
