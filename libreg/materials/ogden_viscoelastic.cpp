#include "materials/ogden_viscoelastic.h"

#include <cmath>
#include <string>

#include "materials/isochoric_split.h"
#include "materials/parameter_check.h"

namespace brainshift {

namespace {
constexpr const char* kName = "Ogden viscoelastic";

// e = e^(−x), γ = (1 − e^(−x))/x (→ 1 as x → 0), x = Δt/τ.
void decay(double dt, double tau, double& e, double& gamma) {
  const double x = dt / tau;
  e = std::exp(-x);
  gamma = x > 1e-12 ? -std::expm1(-x) / x : 1.0 - 0.5 * x;
}
}  // namespace

OgdenViscoelastic::OgdenViscoelastic(Ogden elastic_, std::vector<PronyTerm> prony_)
    : elastic(std::move(elastic_)), prony(std::move(prony_)) {
  if (static_cast<int>(prony.size()) > kMaxTerms)
    detail::badParameter(kName, "prony", static_cast<double>(prony.size()), "must have at most 4 terms");
  double sum = 0;
  for (std::size_t k = 0; k < prony.size(); ++k) {
    const std::string idx = "[" + std::to_string(k) + "]";
    if (!(std::isfinite(prony[k].g) && prony[k].g >= 0)) detail::badParameter(kName, "g" + idx, prony[k].g, "must be >= 0");
    detail::requirePositive(kName, "tau" + idx, prony[k].tau, "s");
    sum += prony[k].g;
  }
  if (!(sum < 1.0)) detail::badParameter(kName, "g", sum, "(sum of the g_k) must be < 1");
}

OgdenViscoelastic OgdenViscoelastic::seedBrain(double nu) {
  detail::requirePoisson(kName, nu);
  const double mu0 = 842.0;
  return OgdenViscoelastic(Ogden({{mu0, -4.7}}, 2.0 * mu0 * (1 + nu) / (3.0 * (1 - 2 * nu))),
                           {{0.450, 0.5}, {0.365, 50.0}});
}

double OgdenViscoelastic::gInfinity() const {
  double g = 1.0;
  for (const auto& p : prony) g -= p.g;
  return g;
}

double OgdenViscoelastic::relaxation(double t) const {
  double r = gInfinity();
  for (const auto& p : prony) r += p.g * std::exp(-t / p.tau);
  return r;
}

Ogden OgdenViscoelastic::longTerm() const {
  Ogden o = elastic;
  for (auto& t : o.terms) t.mu *= gInfinity();
  return o;
}

double OgdenViscoelastic::gammaBar(double dt) const {
  double gb = gInfinity();
  for (const auto& p : prony) {
    double e, gamma;
    decay(dt, p.tau, e, gamma);
    gb += p.g * gamma;
  }
  return gb;
}

Eigen::Matrix3d OgdenViscoelastic::history(const State& s, double dt) const {
  // Q = Σ_k g_k (e_k h_k − γ_k S_e,n)
  Vector6d Q = Vector6d::Zero();
  for (std::size_t k = 0; k < prony.size(); ++k) {
    double e, gamma;
    decay(dt, prony[k].tau, e, gamma);
    Q += prony[k].g * (e * s.col(1 + static_cast<int>(k)) - gamma * s.col(0));
  }
  return fromVoigt(Q);
}

Eigen::Matrix3d OgdenViscoelastic::stress(const Eigen::Matrix3d& C, const State& s, double dt) const {
  const SplitKinematics k = splitKinematics(C);
  return gammaBar(dt) * elastic.isochoricStress(C) + history(s, dt) + volumetricStress(k, elastic.kappa);
}

Matrix6d OgdenViscoelastic::tangent(const Eigen::Matrix3d& C, const State&, double dt) const {
  const SplitKinematics k = splitKinematics(C);
  return gammaBar(dt) * elastic.isochoricTangent(C) + volumetricTangent(k, elastic.kappa);
}

double OgdenViscoelastic::algorithmicEnergy(const Eigen::Matrix3d& C, const State& s, double dt) const {
  const SplitKinematics k = splitKinematics(C);
  const double Wvol = volumetricEnergy(k.J, elastic.kappa);
  const double Wiso = elastic.energy(C) - Wvol;  // W̄_e
  return gammaBar(dt) * Wiso + Wvol + 0.5 * (history(s, dt).array() * C.array()).sum();
}

void OgdenViscoelastic::advance(const Eigen::Matrix3d& C, State& s, double dt) const {
  const Vector6d Se = toVoigt(elastic.isochoricStress(C));
  for (std::size_t k = 0; k < prony.size(); ++k) {
    double e, gamma;
    decay(dt, prony[k].tau, e, gamma);
    const int c = 1 + static_cast<int>(k);
    s.col(c) = e * s.col(c) + gamma * (Se - s.col(0));
  }
  s.col(0) = Se;
}

}  // namespace brainshift
