#include "materials/ogden.h"

#include <cmath>
#include <string>

#include "materials/isochoric_split.h"
#include "materials/parameter_check.h"
#include "materials/spectral_function.h"

namespace brainshift {

namespace {
constexpr const char* kName = "Ogden";

// g(c) = Σ_p (2μ_p/α_p) c^(α_p/2 − 1)
double gOf(const std::vector<OgdenTerm>& terms, double c) {
  double g = 0;
  for (const auto& t : terms) g += 2.0 * t.mu / t.alpha * std::pow(c, 0.5 * t.alpha - 1.0);
  return g;
}

struct IsoParts {
  Eigen::Matrix3d Sbar;
  Matrix6d CCbar;
};

IsoParts fictitious(const std::vector<OgdenTerm>& terms, const Eigen::Matrix3d& Cbar, bool withTangent) {
  const Spectral s = spectralDecomposition(Cbar);
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) g[i] = gOf(terms, s.c[i]);
  IsoParts out;
  out.Sbar = s.n * g.asDiagonal() * s.n.transpose();
  if (withTangent) {
    Eigen::Matrix3d g1;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double d = 0;
        for (const auto& t : terms)
          d += 2.0 * t.mu / t.alpha * powerDividedDifference(s.c[i], s.c[j], 0.5 * t.alpha - 1.0);
        g1(i, j) = d;
      }
    out.CCbar = 2.0 * spectralDerivative(s, g1);
  }
  return out;
}
}  // namespace

Ogden::Ogden(std::vector<OgdenTerm> terms_, double kappa_) : terms(std::move(terms_)), kappa(kappa_) {
  if (terms.empty()) throw InputError("Ogden: parameter 'terms' must hold at least one (mu, alpha) term");
  for (std::size_t p = 0; p < terms.size(); ++p) {
    const std::string idx = "[" + std::to_string(p) + "]";
    if (!(std::isfinite(terms[p].alpha) && terms[p].alpha != 0.0))
      detail::badParameter(kName, "alpha" + idx, terms[p].alpha, "must be finite and non-zero");
    if (!std::isfinite(terms[p].mu)) detail::badParameter(kName, "mu" + idx, terms[p].mu, "must be finite");
  }
  if (!(shearModulus() > 0))
    detail::badParameter(kName, "mu", shearModulus(), "(sum of the terms' mu) must be > 0 Pa");
  detail::requirePositive(kName, "kappa", kappa);
}

Ogden Ogden::fromYoungPoisson(double E, double alpha, double nu) {
  detail::requirePositive(kName, "E", E);
  detail::requirePoisson(kName, nu);
  return Ogden({{detail::shearModulus(E, nu), alpha}}, detail::bulkModulus(E, nu));
}

double Ogden::shearModulus() const {
  double mu = 0;
  for (const auto& t : terms) mu += t.mu;
  return mu;
}

double Ogden::energy(const Eigen::Matrix3d& C) const {
  const SplitKinematics k = splitKinematics(C);
  const Spectral s = spectralDecomposition(k.Cbar);
  double W = 0;
  for (const auto& t : terms) {
    double sum = 0;
    for (int i = 0; i < 3; ++i) sum += std::pow(s.c[i], 0.5 * t.alpha);
    W += 2.0 * t.mu / (t.alpha * t.alpha) * (sum - 3.0);
  }
  return W + volumetricEnergy(k.J, kappa);
}

Eigen::Matrix3d Ogden::isochoricStress(const Eigen::Matrix3d& C) const {
  const SplitKinematics k = splitKinematics(C);
  return brainshift::isochoricStress(k, fictitious(terms, k.Cbar, false).Sbar);
}

Matrix6d Ogden::isochoricTangent(const Eigen::Matrix3d& C) const {
  const SplitKinematics k = splitKinematics(C);
  const IsoParts f = fictitious(terms, k.Cbar, true);
  return brainshift::isochoricTangent(k, f.Sbar, f.CCbar, brainshift::isochoricStress(k, f.Sbar));
}

Eigen::Matrix3d Ogden::stress(const Eigen::Matrix3d& C) const {
  const SplitKinematics k = splitKinematics(C);
  return splitStress(k, fictitious(terms, k.Cbar, false).Sbar, kappa);
}

void Ogden::pk1(const double* F, double* P) const {
  if (terms.size() == 1) return fixed<1>().pk1(F, P);
  if (terms.size() == 2) return fixed<2>().pk1(F, P);
  using RowMajor = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  const Eigen::Matrix3d Fm = Eigen::Map<const RowMajor>(F);
  Eigen::Map<RowMajor> Pm(P);
  Pm = Fm * stress(Fm.transpose() * Fm);
}

Matrix6d Ogden::tangent(const Eigen::Matrix3d& C) const {
  const SplitKinematics k = splitKinematics(C);
  const IsoParts f = fictitious(terms, k.Cbar, true);
  return brainshift::isochoricTangent(k, f.Sbar, f.CCbar, brainshift::isochoricStress(k, f.Sbar)) +
         volumetricTangent(k, kappa);
}

}  // namespace brainshift
