#include <gtest/gtest.h>

#include "materials/uniaxial.h"

using namespace brainshift;

// Closed-form incompressible uniaxial laws, reproduced at the material level with a
// near-incompressible κ and the lateral stretch solved for zero lateral stress.
TEST(Uniaxial, OgdenAndNeoHookeanMatchClosedFormsWithinOnePercent) {
  const Ogden ogden({{400, -4.7}}, 400 * 2e3);
  const Ogden ogden3({{300, 2.0}, {100, -3.0}, {20, 6.5}}, 420 * 2e3);
  const NeoHookean nh(1000, 1000 * 2e3);
  double worst = 0;
  for (double l = 0.6; l <= 1.4001; l += 0.02) {
    if (std::abs(l - 1) < 1e-9) continue;  // P = 0 there
    const double e1 = uniaxialStress(ogden, l).nominalStress / ogdenUniaxial(ogden.terms, l) - 1;
    const double e2 = uniaxialStress(ogden3, l).nominalStress / ogdenUniaxial(ogden3.terms, l) - 1;
    const double e3 = uniaxialStress(nh, l).nominalStress / neoHookeanUniaxial(1000, l) - 1;
    EXPECT_LT(std::abs(e1), 0.01) << "Ogden, stretch " << l;
    EXPECT_LT(std::abs(e2), 0.01) << "Ogden 3 terms, stretch " << l;
    EXPECT_LT(std::abs(e3), 0.01) << "neo-Hookean, stretch " << l;
    worst = std::max({worst, std::abs(e1), std::abs(e2), std::abs(e3)});
  }
  std::printf("material-level uniaxial: worst relative deviation from closed forms %.2e (kappa/mu = 2000)\n", worst);
}

TEST(Uniaxial, OgdenSeedValues) {
  // DESIGN.md §3: Ogden (E = 1200 Pa, α = −4.7) gives 157 Pa at 1.2, −481 at 0.8, −1195 at 0.7
  const std::vector<OgdenTerm> t{{400, -4.7}};
  EXPECT_NEAR(ogdenUniaxial(t, 1.2), 157, 1);
  EXPECT_NEAR(ogdenUniaxial(t, 0.8), -481, 1);
  EXPECT_NEAR(ogdenUniaxial(t, 0.7), -1195, 2);
}

// The table in docs/materials.md (seed Fig. 10 range): bi-modular (1800/900 Pa) against
// Ogden (E = 1200 Pa, α = −4.7), both from the 3-D models (κ = 2000 μ).
TEST(Uniaxial, BimodularVersusOgdenTable) {
  const Bimodular bm(600, 300, 450 * 2e3);
  const Ogden og({{400, -4.7}}, 400 * 2e3);
  std::printf("| stretch λ | bi-modular P (Pa) | Ogden P (Pa) | difference (Pa) | difference (%% of Ogden) |\n");
  std::printf("|---:|---:|---:|---:|---:|\n");
  for (int i = 0; i <= 12; ++i) {
    const double l = 0.7 + 0.05 * i;
    if (i == 6) {
      std::printf("| %.2f | 0.0 | 0.0 | 0.0 | — |\n", l);
      continue;
    }
    const double pb = uniaxialStress(bm, l).nominalStress, po = uniaxialStress(og, l).nominalStress;
    std::printf("| %.2f | %.1f | %.1f | %+.1f | %+.1f |\n", l, pb, po, pb - po, 100 * (pb - po) / po);
    // "almost perfect in extension": within 7 % of the stress at λ = 1.3 (204 Pa);
    // "well up to ~20 % compression": within 10 % of the stress at λ = 0.8 (481 Pa).
    if (l > 1.0) {
      EXPECT_LT(std::abs(pb - po), 0.07 * 204) << l;
    } else if (l >= 0.799) {
      EXPECT_LT(std::abs(pb - po), 0.10 * 481) << l;
    }
  }
}
