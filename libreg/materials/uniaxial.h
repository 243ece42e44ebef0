#pragma once
// Homogeneous uniaxial-stress states of a material and the incompressible closed forms
// they are checked against (used by the tests and by docs/materials.md).
#include <vector>

#include "materials/material.h"

namespace brainshift {

/// Point of a uniaxial-stress curve: F = diag(λ, l, l) with the lateral stress zero.
struct UniaxialPoint {
  double time = 0.0;            ///< s (viscoelastic ramps; 0 otherwise)
  double stretch = 1.0;         ///< axial stretch λ
  double lateralStretch = 1.0;  ///< lateral stretch l solving S₂₂ = S₃₃ = 0
  double nominalStress = 0.0;   ///< axial first Piola–Kirchhoff stress P₁₁, Pa
};

/// Uniaxial stress state at axial stretch λ > 0 (viscoelastic: fully relaxed).
UniaxialPoint uniaxialStress(const Material& m, double lambda);

/// Incompressible neo-Hookean: P = μ (λ − λ⁻²), Pa.
double neoHookeanUniaxial(double mu, double lambda);
/// Incompressible Ogden (seed's normalisation): P = Σ (2μ_p/α_p)(λ^(α_p−1) − λ^(−α_p/2−1)), Pa.
double ogdenUniaxial(const std::vector<OgdenTerm>& terms, double lambda);
/// Incompressible bi-modular: P = (E/3)(λ − λ⁻²), E = Ec for λ < 1 and Et for λ ≥ 1, Pa.
double bimodularUniaxial(double Ecompression, double Eextension, double lambda);

/// Constant-speed uniaxial compression (or extension) of a viscoelastic sample of height
/// heightMm at crosshead speed speedMmPerMin (> 0 compresses) down to finalStretch, in
/// `steps` equal time steps; returns steps + 1 points starting at λ = 1.
std::vector<UniaxialPoint> uniaxialRamp(const OgdenViscoelastic& m, double speedMmPerMin, double heightMm,
                                        double finalStretch, int steps);

}  // namespace brainshift
