#include <gtest/gtest.h>

#include "fem/surface_load.h"
#include "fem_test_util.h"

using namespace brainshift;
using namespace brainshift::test;

// A uniform pressure on a closed surface has zero resultant; on one face its resultant is
// p·A along −n; a linear traction's first moment is exact — for linear and quadratic models.
TEST(SurfaceLoad, PressureResultantsAreExact) {
  const TetMesh mesh = jitteredBox(3, 2.0);
  std::vector<int> all(static_cast<std::size_t>(mesh.facets.cols())), top;
  for (int f = 0; f < mesh.facets.cols(); ++f) {
    all[f] = f;
    bool up = true;
    for (int k = 0; k < 3; ++k) up = up && mesh.X(2, mesh.facets(k, f)) > 6 - 1e-9;
    if (up) top.push_back(f);
  }
  for (TetFormulation form : {TetFormulation::Linear, TetFormulation::Quadratic}) {
    const FeModel model(mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.45), 1e-6}}, {form, 0});
    EXPECT_LT(pressureLoad(model, mesh, all, 250.0).rowwise().sum().norm(), 1e-9) << formulationName(form);
    const Eigen::Vector3d R = pressureLoad(model, mesh, top, 250.0).rowwise().sum();
    EXPECT_NEAR(R.z(), -250.0 * 36.0, 1e-8) << formulationName(form);
    // t = (0, 0, x): Σ f_z x_a = ∫ x² dA = 6 · 6³/3 on the top face
    const Eigen::Matrix3Xd f = surfaceTractionLoad(model, mesh, top, [](const Eigen::Vector3d& X) {
      return Eigen::Vector3d(0, 0, X.x());
    });
    EXPECT_NEAR((f.row(2).array() * model.referencePositions().row(0).array()).sum(), 6.0 * 216.0 / 3.0, 1e-8);
  }
}
