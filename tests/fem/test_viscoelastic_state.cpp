// Viscous overstress forces: for a homogeneous deformation the total nodal force of every
// formulation must be that of the material's step stress, Σ_a f_a ⊗ X_a = V · F S_step(C)
// (linear completeness of the shape functions), with zero force on interior nodes.
#include <gtest/gtest.h>

#include "fem/viscoelastic_state.h"
#include "fem_test_util.h"

using namespace brainshift;
using namespace brainshift::test;

TEST(ViscoelasticState, OverstressGivesTheStepStressOfAHomogeneousDeformation) {
  const TetMesh mesh = jitteredBox(3, 10.0 / 3, 0.15);
  const OgdenViscoelastic mat = OgdenViscoelastic::seedBrain(0.45);
  Eigen::Matrix3d A0, A1;
  A0 << 1.05, 0.02, 0, 0.01, 0.97, 0.03, 0, -0.02, 1.01;
  A1 << 1.12, 0.05, -0.02, 0.02, 0.93, 0.04, 0.01, -0.03, 0.98;
  const double dt = 0.1;
  // expected: the material's step stress after committing C0
  OgdenViscoelastic::State s = OgdenViscoelastic::State::Zero();
  mat.advance(A0.transpose() * A0, s, dt);
  const Eigen::Matrix3d P = A1 * mat.stress(A1.transpose() * A1, s, dt);
  for (TetFormulation form : allFormulations()) {
    const FeModel model(mesh, {{1, mat, 1e-3}}, {form, 1});
    ViscoelasticState state = makeViscoelasticState(model);
    ASSERT_EQ(static_cast<int>(state.elements.size()), model.elementCount());
    commitViscoelasticState(model, state, affineField(model, A0), dt);
    const Eigen::Matrix3Xd u1 = affineField(model, A1);
    Eigen::Matrix3Xd f;
    ForceWorkspace ws = model.makeWorkspace();
    model.internalForce(u1, f, ws);
    addViscousOverstress(model, state, u1, dt, f);
    const Eigen::Matrix3d M = f * model.referencePositions().transpose();  // Σ_a f_a ⊗ X_a
    const std::vector<bool> boundary = onBoundary(model, 0, 10);
    double interior = 0;
    for (int n = 0; n < model.nodeCount(); ++n)
      if (!boundary[n]) interior = std::max(interior, f.col(n).norm());
    const double err = (M / 1000.0 - P).norm() / P.norm();
    std::printf("%s: |Σ f⊗X/V − F S_step| / |P| = %.2e, max interior |f| = %.2e uN\n", formulationName(form), err,
                interior);
    EXPECT_LT(err, 1e-10) << formulationName(form);
    EXPECT_LT(interior, 1e-9 * P.norm() * 10) << formulationName(form);
    // and without the overstress it is the relaxed response, which differs
    model.internalForce(u1, f, ws);
    EXPECT_GT(((f * model.referencePositions().transpose()) / 1000.0 - P).norm() / P.norm(), 0.1);
  }
}
