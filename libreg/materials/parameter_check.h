#pragma once
// Validation of material parameters: bad values are input errors naming the parameter.
#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"

namespace brainshift::detail {

[[noreturn]] inline void badParameter(const std::string& material, const std::string& name, double value,
                                      const std::string& rule) {
  std::ostringstream os;
  os << material << ": parameter '" << name << "' " << rule << " (got " << value << ")";
  throw InputError(os.str());
}

/// Throws unless value is finite and > 0.
inline void requirePositive(const std::string& material, const std::string& name, double value,
                            const char* unit = "Pa") {
  if (!(std::isfinite(value) && value > 0))
    badParameter(material, name, value, std::string("must be a finite value > 0 ") + unit);
}

/// Throws unless −1 < ν < 0.5 (ν = 0.5 is exact incompressibility, not representable here).
inline void requirePoisson(const std::string& material, double nu) {
  if (!(std::isfinite(nu) && nu > -1.0 && nu < 0.5))
    badParameter(material, "nu", nu,
                 "must satisfy -1 < nu < 0.5 (nu = 0.5 is exact incompressibility; use 0.49-0.4999)");
}

/// Bulk modulus κ = E / (3 (1 − 2ν)), Pa.
inline double bulkModulus(double E, double nu) { return E / (3.0 * (1.0 - 2.0 * nu)); }
/// Shear modulus μ = E / (2 (1 + ν)), Pa.
inline double shearModulus(double E, double nu) { return E / (2.0 * (1.0 + nu)); }

}  // namespace brainshift::detail
