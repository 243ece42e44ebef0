#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>

#include "fem/boundary_conditions.h"
#include "fem/fictitious_masses.h"
#include "fem/tangent_stiffness.h"
#include "fem_test_util.h"

using namespace brainshift;
using namespace brainshift::test;

namespace {
struct Block {
  TetMesh mesh = jitteredBox(3, 2.0);
  std::unique_ptr<FeModel> model;
  DofConstraints dofs;
  explicit Block(TetFormulation f) {
    FeModelOptions o;
    o.formulation = f;
    model = std::make_unique<FeModel>(mesh, std::vector<RegionMaterial>{{1, Ogden::fromYoungPoisson(1200, -4.7, 0.49)}}, o);
    BoundaryConditions bc;
    bc.fixedNodes = {0};
    dofs = resolveBoundaryConditions(*model, bc);
  }
  // λmax(M⁻¹K) over the free DOFs at rest, K the consistent tangent.
  double lambdaMax(const Eigen::VectorXd& mass) const {
    TangentStiffness T(*model, dofs);
    T.assemble(Eigen::Matrix3Xd::Zero(3, model->nodeCount()));
    const Eigen::SparseMatrix<double> full = T.matrix().selfadjointView<Eigen::Lower>();
    const Eigen::MatrixXd K = Eigen::MatrixXd(full);
    Eigen::VectorXd s(T.freeCount());
    for (int i = 0; i < 3 * model->nodeCount(); ++i)
      if (T.freeIndex()[i] >= 0) s[T.freeIndex()[i]] = 1.0 / std::sqrt(mass[i / 3]);
    const Eigen::MatrixXd A = s.asDiagonal() * K * s.asDiagonal();
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  }
};
}  // namespace

// The masses exist to make every element run at the same stable step: λmax(M⁻¹K) ≤ 1,
// with the element bounds alone and with the stiffness floor (heavier masses only lower it).
TEST(FictitiousMasses, BoundTheLargestEigenvalueByOne) {
  for (TetFormulation f : {TetFormulation::Linear, TetFormulation::NodalAveragedPressure}) {
    Block b(f);
    for (bool floor : {false, true}) {
      StiffnessBoundCache cache;
      const FictitiousMasses m(*b.model, b.dofs, floor, cache);
      EXPECT_EQ(m.stiffnessFloored(), floor);
      const double lmax = b.lambdaMax(m.mass());
      EXPECT_LE(lmax, 1.0) << formulationName(f) << (floor ? ", stiffness floor" : "");
      EXPECT_GT(lmax, 0.01) << "the bound should not be wildly loose";
      EXPECT_LT((m.mass().cwiseProduct(m.inverse()).array() - 1.0).abs().maxCoeff(), 1e-15);
    }
  }
}

// Densities raised by 1.2 × a need above them: masses scale exactly; a need below changes
// nothing; the rigorous bound at rest brings the original masses back.
TEST(FictitiousMasses, RaisesDensitiesWhereTheBoundGrew) {
  Block b(TetFormulation::Linear);
  StiffnessBoundCache cache;
  FictitiousMasses m(*b.model, b.dofs, false, cache);
  const Eigen::VectorXd m0 = m.mass();
  const Eigen::Matrix3Xd u0 = Eigen::Matrix3Xd::Zero(3, b.model->nodeCount());
  Eigen::VectorXd need;
  b.model->stiffnessBound(u0, need);  // the densities in use
  EXPECT_FALSE(m.raiseDensities(need));
  EXPECT_TRUE(m.raiseDensities(2.0 * need));
  EXPECT_LT((m.mass() - 2.4 * m0).cwiseAbs().maxCoeff(), 1e-12 * m0.maxCoeff());
  m.resetToBound(u0);
  EXPECT_LT((m.mass() - m0).cwiseAbs().maxCoeff(), 1e-12 * m0.maxCoeff());
}
