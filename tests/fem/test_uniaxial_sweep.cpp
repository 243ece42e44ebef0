#include <gtest/gtest.h>

#include "fem/dynamic_relaxation.h"
#include "materials/uniaxial.h"
#include "uniaxial_block.h"

using namespace brainshift;
using namespace brainshift::test;

// The full 0.6–1.4 sweep (step 0.05) with dynamic relaxation and both linear formulations.
TEST(UniaxialSweep, DynamicRelaxationWithinOnePercentOfClosedForms) {
  const std::vector<std::pair<Material, double (*)(double)>> cases{
      {NeoHookean(1000, 5e5), [](double l) { return neoHookeanUniaxial(1000, l); }},
      {Ogden({{400, -4.7}}, 2e5), [](double l) { return ogdenUniaxial({{400, -4.7}}, l); }},
      {Bimodular(600, 300, 2.25e5), [](double l) { return bimodularUniaxial(1800, 900, l); }}};
  double worst = 0;
  for (TetFormulation f : {TetFormulation::Linear, TetFormulation::NodalAveragedPressure})
    for (const auto& [mat, closedForm] : cases)
      for (int i = 0; i <= 16; ++i) {
        const double l = 0.6 + 0.05 * i;
        if (i == 8) continue;
        const UniaxialBlock b = uniaxialBlock(3, 10.0, l);
        const FeModel model(b.mesh, {{1, mat, 1e-6}}, {f, 0});
        Eigen::Matrix3Xd u;
        DynamicRelaxationOptions opt;
        opt.tolerance = 2e-5;
        const SolveReport rep = solveDynamicRelaxation(model, b.bc, u, opt);
        ASSERT_EQ(rep.status, SolveStatus::Converged) << rep.message;
        const double dev = topNominalStress(model, b, u) / closedForm(l) - 1;
        EXPECT_LT(std::abs(dev), 0.01) << materialName(mat) << " stretch " << l;
        worst = std::max(worst, std::abs(dev));
      }
  std::printf("DR uniaxial sweep 0.6-1.4: worst deviation %.3f %%\n", 100 * worst);
}
