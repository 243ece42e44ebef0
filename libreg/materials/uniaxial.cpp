#include "materials/uniaxial.h"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <type_traits>

namespace brainshift {

namespace {
Eigen::Matrix3d uniaxialC(double lambda, double l) {
  return Eigen::Vector3d(lambda * lambda, l * l, l * l).asDiagonal();
}

// Root of an increasing function g on (0, ∞) near l0: bracket, then Illinois regula falsi.
double solveLateral(const std::function<double(double)>& g, double l0) {
  double lo = 0.9 * l0, hi = 1.1 * l0;
  double glo = g(lo), ghi = g(hi);
  for (int i = 0; i < 60 && glo > 0; ++i) { hi = lo; ghi = glo; lo *= 0.7; glo = g(lo); }
  for (int i = 0; i < 60 && ghi < 0; ++i) { lo = hi; glo = ghi; hi *= 1.4; ghi = g(hi); }
  if (!(glo <= 0 && ghi >= 0)) throw std::runtime_error("uniaxialStress: lateral stretch not bracketed");
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    const double x = (lo * ghi - hi * glo) / (ghi - glo);
    const double gx = g(x);
    if (gx == 0 || hi - lo < 1e-15 * x) return x;
    if (gx < 0) {
      lo = x; glo = gx;
      if (side == -1) ghi *= 0.5;
      side = -1;
    } else {
      hi = x; ghi = gx;
      if (side == 1) glo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

UniaxialPoint pointFrom(double lambda, double l, const Eigen::Matrix3d& S) {
  UniaxialPoint p;
  p.stretch = lambda;
  p.lateralStretch = l;
  p.nominalStress = lambda * S(0, 0);  // P = F S
  return p;
}
}  // namespace

UniaxialPoint uniaxialStress(const Material& m, double lambda) {
  if (std::holds_alternative<LinearElastic>(m)) {
    const auto& le = std::get<LinearElastic>(m);
    const double nu = le.lambda / (2 * (le.lambda + le.mu));
    const double E = le.mu * (3 * le.lambda + 2 * le.mu) / (le.lambda + le.mu);
    UniaxialPoint p;
    p.stretch = lambda;
    p.lateralStretch = 1 - nu * (lambda - 1);
    p.nominalStress = E * (lambda - 1);
    return p;
  }
  const auto S = [&](const Eigen::Matrix3d& C) -> Eigen::Matrix3d {
    return std::visit(
        [&](const auto& x) -> Eigen::Matrix3d {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, LinearElastic>) return Eigen::Matrix3d::Zero();  // handled above
          else if constexpr (std::is_same_v<T, OgdenViscoelastic>) return x.longTerm().stress(C);
          else return x.stress(C);
        },
        m);
  };
  const double l = solveLateral([&](double x) { return S(uniaxialC(lambda, x))(1, 1); }, 1.0 / std::sqrt(lambda));
  return pointFrom(lambda, l, S(uniaxialC(lambda, l)));
}

double neoHookeanUniaxial(double mu, double lambda) { return mu * (lambda - 1.0 / (lambda * lambda)); }

double ogdenUniaxial(const std::vector<OgdenTerm>& terms, double lambda) {
  double P = 0;
  for (const auto& t : terms)
    P += 2.0 * t.mu / t.alpha * (std::pow(lambda, t.alpha - 1) - std::pow(lambda, -0.5 * t.alpha - 1));
  return P;
}

double bimodularUniaxial(double Ec, double Et, double lambda) {
  return (lambda < 1 ? Ec : Et) / 3.0 * (lambda - 1.0 / (lambda * lambda));
}

std::vector<UniaxialPoint> uniaxialRamp(const OgdenViscoelastic& m, double speedMmPerMin, double heightMm,
                                        double finalStretch, int steps) {
  const double totalTime = std::abs(1.0 - finalStretch) * heightMm / (speedMmPerMin / 60.0);
  const double dt = totalTime / steps;
  OgdenViscoelastic::State state = OgdenViscoelastic::State::Zero();
  std::vector<UniaxialPoint> out;
  out.push_back(UniaxialPoint{});
  double l = 1.0;
  for (int n = 1; n <= steps; ++n) {
    const double lambda = 1.0 + (finalStretch - 1.0) * n / steps;
    l = solveLateral([&](double x) { return m.stress(uniaxialC(lambda, x), state, dt)(1, 1); }, l);
    const Eigen::Matrix3d C = uniaxialC(lambda, l);
    UniaxialPoint p = pointFrom(lambda, l, m.stress(C, state, dt));
    p.time = n * dt;
    out.push_back(p);
    m.advance(C, state, dt);
  }
  return out;
}

}  // namespace brainshift
