#include <gtest/gtest.h>

#include <cmath>

#include "fem/newton_solver.h"
#include "fem_test_util.h"
#include "manufactured_solution.h"

using namespace brainshift;
using namespace brainshift::test;

TEST(TetQuadrature14, IsExactForDegreeFive) {
  const auto q = tetQuadrature14();
  auto fact = [](int n) { double f = 1; for (int i = 2; i <= n; ++i) f *= i; return f; };
  // (1/V) ∫ L0^a L1^b L2^c L3^d = 3! a! b! c! d! / (a+b+c+d+3)!
  for (int a = 0; a <= 5; ++a)
    for (int b = 0; a + b <= 5; ++b)
      for (int c = 0; a + b + c <= 5; ++c) {
        double s = 0;
        for (const auto& p : q) s += p.w * std::pow(p.L[0], a) * std::pow(p.L[1], b) * std::pow(p.L[2], c);
        EXPECT_NEAR(s, 6 * fact(a) * fact(b) * fact(c) / fact(a + b + c + 3), 1e-14) << a << b << c;
      }
}

// Smooth finite-strain manufactured solution (strains up to ~16 %), compressible
// neo-Hookean, Newton to 1e-10: the L2 displacement error converges as h² for linear
// and h³ for quadratic tets.
TEST(ConvergenceOrder, LinearTetsSecondOrderQuadraticTetsThirdOrder) {
  const Material mat = NeoHookean(1000, 3000);
  const ManufacturedSolution s;
  struct Series {
    TetFormulation f;
    std::vector<int> cells;
    double expected;
  };
  for (const Series& ser : {Series{TetFormulation::Linear, {4, 8, 16}, 2.0}, Series{TetFormulation::Quadratic, {4, 6, 8}, 3.0}}) {
    std::vector<double> err;
    for (int n : ser.cells) {
      BoxMeshOptions o;
      o.nx = o.ny = o.nz = n;
      o.size = Eigen::Vector3d::Constant(s.L);
      const TetMesh mesh = boxMesh(o);
      const FeModel model(mesh, {{1, mat, 1e-6}}, {ser.f, 0});
      const BoundaryConditions bc = manufacturedProblem(model, mat, s);
      Eigen::Matrix3Xd u;
      NewtonOptions opt;
      opt.displacementTolerance = 1e-10;
      const SolveReport rep = solveNewton(model, bc, u, opt);
      ASSERT_EQ(rep.status, SolveStatus::Converged) << rep.message;
      err.push_back(relativeL2Error(model, u, s));
    }
    for (std::size_t i = 1; i < err.size(); ++i) {
      const double order = std::log(err[i - 1] / err[i]) / std::log(double(ser.cells[i]) / ser.cells[i - 1]);
      std::printf("%s tets: h = L/%d -> L/%d: L2 error %.3e -> %.3e, observed order %.2f\n",
                  formulationName(ser.f), ser.cells[i - 1], ser.cells[i], err[i - 1], err[i], order);
      EXPECT_NEAR(order, ser.expected, 0.3) << formulationName(ser.f);
    }
  }
}
