#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <random>

#include "fem/element_tangent.h"
#include "fem/fe_model_data.h"
#include "fem/linear_tet_kernel.h"
#include "fem/tangent_stiffness.h"
#include "fem_test_util.h"

using namespace brainshift;
using namespace brainshift::test;

namespace {
// A jittered box split at x = 3 into labels 1 and 2 (nodal averaging patches cross it).
TetMesh twoRegionBox() {
  TetMesh mesh = jitteredBox(3);
  for (int t = 0; t < mesh.tetCount(); ++t) mesh.labels[t] = mesh.X(0, mesh.tets(0, t)) < 3 ? 1 : 2;
  return mesh;
}
// Every kernel material, paired across the interface.
std::vector<std::vector<RegionMaterial>> twoRegionMaterials() {
  return {{{1, NeoHookean::fromYoungPoisson(3000, 0.45), 1e-6}, {2, Bimodular::fromYoungPoisson(1800, 900, 0.49), 1e-6}},
          {{1, Ogden::fromYoungPoisson(1200, -4.7, 0.45), 1e-6}, {2, LinearElastic::fromYoungPoisson(500, 0.3), 1e-6}}};
}
}  // namespace

// K v equals the directional derivative of f_int (central differences) on the free DOFs,
// for every formulation, with two regions (nodal averaging patches cross the interface),
// and K is the lower triangle of a symmetric matrix.
TEST(TangentStiffness, IsTheDerivativeOfTheInternalForce) {
  const TetMesh mesh = twoRegionBox();
  const std::vector<std::vector<RegionMaterial>> materialSets = twoRegionMaterials();
  std::mt19937 rng(3);
  std::normal_distribution<double> N01;
  for (TetFormulation f : allFormulations())
    for (const auto& regs : materialSets) {
      const FeModel model(mesh, regs, {f, 0});
      BoundaryConditions bc;
      for (int n = 0; n < mesh.nodeCount(); ++n)
        if (mesh.X(2, n) < 1e-9) bc.fixedNodes.push_back(n);
      const DofConstraints dofs = resolveBoundaryConditions(model, bc);
      TangentStiffness T(model, dofs);
      Eigen::Matrix3Xd u(3, model.nodeCount()), v(3, model.nodeCount());
      for (int i = 0; i < u.size(); ++i) {
        u.data()[i] = dofs.constrained.data()[i] ? 0.0 : 0.03 * N01(rng);
        v.data()[i] = dofs.constrained.data()[i] ? 0.0 : N01(rng);
      }
      T.assemble(u);
      const Eigen::SparseMatrix<double>& L = T.matrix();
      const Eigen::SparseMatrix<double> K = L.selfadjointView<Eigen::Lower>();
      Eigen::VectorXd vf(T.freeCount());
      for (int i = 0; i < u.size(); ++i)
        if (T.freeIndex()[i] >= 0) vf[T.freeIndex()[i]] = v.data()[i];
      const Eigen::VectorXd Kv = K * vf;
      ForceWorkspace ws = model.makeWorkspace();
      Eigen::Matrix3Xd fp, fm;
      const double h = 1e-6;
      model.internalForce(u + h * v, fp, ws);
      model.internalForce(u - h * v, fm, ws);
      Eigen::VectorXd fd(T.freeCount());
      for (int i = 0; i < u.size(); ++i)
        if (T.freeIndex()[i] >= 0) fd[T.freeIndex()[i]] = (fp.data()[i] - fm.data()[i]) / (2 * h);
      EXPECT_LT((Kv - fd).cwiseAbs().maxCoeff(), 1e-6 * fd.cwiseAbs().maxCoeff()) << formulationName(f);
    }
}

// The closed-form rest diagonal (the masses of dynamic relaxation) is the diagonal of the
// assembled tangent at u = 0, for every formulation, across a material interface (compared
// on the free DOFs: the assembly has no others; one node is fixed so that K_ff exists).
TEST(TangentStiffness, RestDiagonalEqualsTheAssembledDiagonalAtRest) {
  const TetMesh mesh = twoRegionBox();
  const std::vector<std::vector<RegionMaterial>> materialSets = twoRegionMaterials();
  for (TetFormulation f : allFormulations())
    for (const auto& regs : materialSets) {
      const FeModel model(mesh, regs, {f, 0});
      BoundaryConditions bc;
      bc.fixedNodes.push_back(0);
      const DofConstraints dofs = resolveBoundaryConditions(model, bc);
      TangentStiffness T(model, dofs);
      T.assemble(Eigen::Matrix3Xd::Zero(3, model.nodeCount()));
      const Eigen::SparseMatrix<double>& L = T.matrix();
      const Eigen::Matrix3Xd diag = model.restStiffnessDiagonal();
      ASSERT_EQ(diag.cols(), model.nodeCount());
      double worst = 0, largest = 0;
      for (int i = 0; i < diag.size(); ++i) {
        const int fi = T.freeIndex()[i];
        if (fi < 0) continue;
        largest = std::max(largest, std::abs(L.coeff(fi, fi)));
        worst = std::max(worst, std::abs(diag.data()[i] - L.coeff(fi, fi)));
      }
      EXPECT_GT(largest, 0) << formulationName(f);
      EXPECT_LT(worst, 1e-12 * largest) << formulationName(f);
      EXPECT_GT(diag.minCoeff(), 0) << formulationName(f);
    }
}

// The preconditioner's one-ring tangent (SlotCoupling::ElementLumped): the element pattern
// (that of plain linear tets, smaller than the exact two-ring one); where every slot has a
// single element (one tet) the exact tangent itself; equal to it for formulations without
// nodal averaging; and positive definite near rest, so that its Cholesky exists.
TEST(TangentStiffness, ElementLumpedSlotCouplingIsOneRingAndPositiveDefinite) {
  const TetMesh mesh = twoRegionBox();
  const std::vector<RegionMaterial> regs = twoRegionMaterials()[0];
  std::mt19937 rng(5);
  std::normal_distribution<double> N01;
  Eigen::Matrix3Xd u;
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if (mesh.X(2, n) < 1e-9) bc.fixedNodes.push_back(n);
  auto assembled = [&](const FeModel& model, TangentStiffness::SlotCoupling c) {
    if (u.cols() != model.nodeCount()) {  // quadratic models add midside nodes
      u.resize(3, model.nodeCount());
      for (int i = 0; i < u.size(); ++i) u.data()[i] = 0.02 * N01(rng);
    }
    TangentStiffness T(model, resolveBoundaryConditions(model, bc), c);
    T.assemble(u);
    return Eigen::SparseMatrix<double>(T.matrix());
  };
  using C = TangentStiffness::SlotCoupling;
  for (TetFormulation f : allFormulations()) {
    const FeModel model(mesh, regs, {f, 0});
    const Eigen::SparseMatrix<double> exact = assembled(model, C::Exact), lumped = assembled(model, C::ElementLumped);
    if (f != TetFormulation::NodalAveragedPressure) {
      EXPECT_EQ((exact - lumped).norm(), 0.0) << static_cast<int>(f);
      continue;
    }
    const FeModel plain(mesh, regs, {TetFormulation::Linear, 0});
    EXPECT_EQ(lumped.nonZeros(), assembled(plain, C::Exact).nonZeros());
    EXPECT_LT(lumped.nonZeros(), exact.nonZeros());
    EXPECT_GT((exact - lumped).norm(), 1e-3 * exact.norm());
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> llt(lumped);
    EXPECT_EQ(llt.info(), Eigen::Success);
  }
  // One tet: each slot holds one element, so cutting its term to element blocks drops nothing.
  TetMesh tet;
  tet.X.resize(3, 4);
  tet.X << 0, 2.1, 0.3, 0.2, 0, 0.1, 1.9, 0.4, 0, 0.2, 0.1, 2.2;
  tet.tets.resize(4, 1);
  tet.tets << 0, 1, 2, 3;
  tet.labels = Eigen::VectorXi::Constant(1, 2);
  const FeModel one(tet, regs, {TetFormulation::NodalAveragedPressure, 0});
  Eigen::Matrix3Xd v(3, 4);
  for (int i = 0; i < v.size(); ++i) v.data()[i] = 0.05 * N01(rng);
  BoundaryConditions pin;  // one fixed node: the other nine DOFs are compared
  pin.fixedNodes.push_back(0);
  const DofConstraints dofs = resolveBoundaryConditions(one, pin);
  TangentStiffness Te(one, dofs, C::Exact), Tl(one, dofs, C::ElementLumped);
  Te.assemble(v);
  Tl.assemble(v);
  const Eigen::MatrixXd de = Eigen::MatrixXd(Te.matrix()), dl = Eigen::MatrixXd(Tl.matrix());
  EXPECT_LE((de - dl).cwiseAbs().maxCoeff(), 1e-12 * de.cwiseAbs().maxCoeff());
  EXPECT_GT(de.cwiseAbs().maxCoeff(), 0.0);
}

// What ElementLumped drops is exactly the cross-element part of every slot term:
//   xᵀ(K_exact − K_lumped)x = Σ_s κ/(4V_s) [(Σ_{e∋s} V0_e ∇J_e·x)² − Σ_{e∋s} (V0_e ∇J_e·x)²],
// evaluated here slot by slot from the element gradients, at a deformed state, across the
// material interface.
TEST(TangentStiffness, ElementLumpedDropsExactlyTheCrossElementSlotCoupling) {
  const TetMesh mesh = twoRegionBox();
  const FeModel model(mesh, twoRegionMaterials()[0], {TetFormulation::NodalAveragedPressure, 0});
  const FeModelData& d = model.data();
  std::mt19937 rng(9);
  std::normal_distribution<double> N01;
  Eigen::Matrix3Xd u(3, model.nodeCount()), x(3, model.nodeCount());
  for (int i = 0; i < u.size(); ++i) u.data()[i] = 0.05 * N01(rng), x.data()[i] = N01(rng);
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if (mesh.X(2, n) < 1e-9) {
      bc.fixedNodes.push_back(n);
      x.col(n).setZero();  // the tangents hold free DOFs only
    }
  const DofConstraints dofs = resolveBoundaryConditions(model, bc);
  TangentStiffness Te(model, dofs, TangentStiffness::SlotCoupling::Exact),
      Tl(model, dofs, TangentStiffness::SlotCoupling::ElementLumped);
  Te.assemble(u);
  Tl.assemble(u);
  Eigen::VectorXd xf(Te.freeCount());
  for (int i = 0; i < x.size(); ++i)
    if (Te.freeIndex()[i] >= 0) xf[Te.freeIndex()[i]] = x.data()[i];
  const Eigen::SparseMatrix<double> D = Te.matrix() - Tl.matrix();
  const double got = xf.dot(D.selfadjointView<Eigen::Lower>() * xf);
  std::vector<double> ax(static_cast<std::size_t>(d.elementCount()));  // V0_e ∇J_e·x per kernel element
  for (int k = 0; k < d.elementCount(); ++k) {
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> F;
    kernel::deformationGradient(d.lin, k, u.data(), F.data());
    const Eigen::Matrix<double, 12, 1> g = jacobianGradient<4>(linearGradients(d.lin, k), Eigen::Matrix3d(F));
    for (int a = 0; a < 4; ++a) ax[k] += d.lin.V0[k] * g.segment<3>(3 * a).dot(x.col(d.lin.node[a][k]));
  }
  double expected = 0, scale = 0;
  for (int s = 0; s < d.slotCount; ++s) {
    double sum = 0, squares = 0, kappa = 0;
    for (int j = d.slotStart[s]; j < d.slotStart[s + 1]; ++j) {
      const int k = d.slotElement[j];
      sum += ax[k];
      squares += ax[k] * ax[k];
      kappa = d.regions[d.elementRegion[d.schedule.order[k]]].kappa;
    }
    expected += kappa / (4 * d.slotVolume[s]) * (sum * sum - squares);
    scale += kappa / (4 * d.slotVolume[s]) * sum * sum;
  }
  ASSERT_GT(std::abs(expected), 1e-3 * scale);  // the cut part is not negligible here
  EXPECT_NEAR(got, expected, 1e-10 * scale);
}

// The parallel assembly (each part's private elements and slots at once, the interface
// after) gives the serial matrix, for every linear formulation and slot coupling.
TEST(TangentStiffness, ParallelAssemblyEqualsSerial) {
  TetMesh mesh = jitteredBox(8);
  for (int t = 0; t < mesh.tetCount(); ++t) mesh.labels[t] = mesh.X(0, mesh.tets(0, t)) < 3 ? 1 : 2;
  const std::vector<RegionMaterial> regs = twoRegionMaterials()[0];
  BoundaryConditions bc;
  for (int n = 0; n < mesh.nodeCount(); ++n)
    if (mesh.X(2, n) < 1e-9) bc.fixedNodes.push_back(n);
  std::mt19937 rng(11);
  std::normal_distribution<double> N01;
  Eigen::Matrix3Xd u(3, mesh.nodeCount());
  for (int i = 0; i < u.size(); ++i) u.data()[i] = 0.02 * N01(rng);
  using C = TangentStiffness::SlotCoupling;
  for (TetFormulation f : {TetFormulation::Linear, TetFormulation::NodalAveragedPressure})
    for (C c : {C::Exact, C::ElementLumped}) {
      Eigen::SparseMatrix<double> K[2];
      for (int threads : {1, 3}) {
        const FeModel model(mesh, regs, {f, threads});
        if (threads > 1) {  // the model clamps the threads to the hardware's (usableThreadCount)
          const auto& ranges = model.data().schedule.privateRanges;
          ASSERT_LE(ranges.size(), static_cast<std::size_t>(threads));
          for (const auto& r : ranges) ASSERT_FALSE(r.empty());
        }
        TangentStiffness T(model, resolveBoundaryConditions(model, bc), c);
        T.assemble(u);
        K[threads > 1] = T.matrix();
      }
      EXPECT_LE((K[0] - K[1]).norm(), 1e-13 * K[0].norm()) << static_cast<int>(f) << " " << static_cast<int>(c);
      EXPECT_EQ(K[0].nonZeros(), K[1].nonZeros());
    }
}
