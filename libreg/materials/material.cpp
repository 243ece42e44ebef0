#include "materials/material.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>

#include "core/error.h"

namespace brainshift {

std::string materialName(const Material& m) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, LinearElastic>) return "linear elastic";
        else if constexpr (std::is_same_v<T, NeoHookean>) return "neo-Hookean";
        else if constexpr (std::is_same_v<T, Bimodular>) return "bi-modular";
        else if constexpr (std::is_same_v<T, Ogden>) return "Ogden";
        else return "Ogden viscoelastic";
      },
      m);
}

SmallStrainModuli smallStrainModuli(const Material& m) {
  return std::visit(
      [](const auto& x) -> SmallStrainModuli {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, LinearElastic>) return {x.lambda, x.mu};
        else if constexpr (std::is_same_v<T, NeoHookean>) return {x.kappa - 2 * x.mu / 3, x.mu};
        else if constexpr (std::is_same_v<T, Bimodular>) {
          const double mu = std::max(x.muCompression, x.muExtension);
          return {x.kappa - 2 * mu / 3, mu};
        } else if constexpr (std::is_same_v<T, Ogden>) {
          return {x.kappa - 2 * x.shearModulus() / 3, x.shearModulus()};
        } else {
          return {x.elastic.kappa - 2 * x.elastic.shearModulus() / 3, x.elastic.shearModulus()};
        }
      },
      m);
}

Eigen::Matrix3d firstPiola(const Material& m, const Eigen::Matrix3d& F) {
  return std::visit(
      [&](const auto& x) -> Eigen::Matrix3d {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, LinearElastic>) {
          return x.stress(0.5 * (F + F.transpose()) - Eigen::Matrix3d::Identity());
        } else if constexpr (std::is_same_v<T, OgdenViscoelastic>) {
          return F * x.longTerm().stress(F.transpose() * F);
        } else {
          return F * x.stress(F.transpose() * F);
        }
      },
      m);
}

Material scaledStiffness(const Material& m, double k) {
  if (!(k > 0) || !std::isfinite(k)) {
    char b[96];
    std::snprintf(b, sizeof b, "scaledStiffness: k must be positive and finite (got %g)", k);
    throw InputError(b);
  }
  auto scaled = [k](Ogden o) {
    for (auto& t : o.terms) t.mu *= k;
    return Ogden(o.terms, o.kappa * k);
  };
  return std::visit(
      [&](const auto& x) -> Material {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, LinearElastic>) return LinearElastic{x.lambda * k, x.mu * k};
        else if constexpr (std::is_same_v<T, NeoHookean>) return NeoHookean{x.mu * k, x.kappa * k};
        else if constexpr (std::is_same_v<T, Bimodular>) return Bimodular(x.muCompression * k, x.muExtension * k, x.kappa * k);
        else if constexpr (std::is_same_v<T, Ogden>) return scaled(x);
        else return OgdenViscoelastic(scaled(x.elastic), x.prony);
      },
      m);
}

}  // namespace brainshift
