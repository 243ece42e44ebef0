#pragma once
// Internal unit system of brainshift, used by every layer below the file/CLI boundary.
//
//   length  millimetre (mm)        time    second (s)        mass  gram (g)
//   force   g·mm/s² = 1 µN         stress  µN/mm² = 1 Pa      density g/mm³
//
// With these base units stress comes out in pascals and lengths in millimetres, so the
// user-facing quantities (mm, s, Pa) need no conversion; only density does
// (kg/m³ → g/mm³), and it is converted here and nowhere else.
namespace brainshift::units {

/// kg/m³ → g/mm³ (1 kg/m³ = 1000 g / 1e9 mm³).
constexpr double densityFromKgPerM3(double rho_kg_m3) { return rho_kg_m3 * 1e-6; }

/// Pa → internal stress unit (identity; kept so call sites state their unit).
constexpr double stressFromPa(double p) { return p; }

/// m/s → mm/s.
constexpr double speedFromMPerS(double v) { return v * 1e3; }

}  // namespace brainshift::units
