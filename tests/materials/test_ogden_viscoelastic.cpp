#include <gtest/gtest.h>

#include "error_message.h"

#include "core/error.h"
#include "fd_check.h"
#include "materials/ogden_viscoelastic.h"
#include "materials/uniaxial.h"

using namespace brainshift;
using namespace brainshift::test;

namespace {
// A state with history: a few steps of loading along a general path.
OgdenViscoelastic::State loadedState(const OgdenViscoelastic& m, double dt) {
  OgdenViscoelastic::State s = OgdenViscoelastic::State::Zero();
  Eigen::Matrix3d G;
  G << 0.1, 0.05, -0.02, 0.0, -0.08, 0.03, 0.01, 0.02, -0.04;
  for (int n = 1; n <= 5; ++n) {
    const Eigen::Matrix3d F = Eigen::Matrix3d::Identity() + (n / 5.0) * G;
    m.advance(F.transpose() * F, s, dt);
  }
  return s;
}
}  // namespace

TEST(OgdenViscoelastic, SeedRelaxationFunction) {
  const OgdenViscoelastic m = OgdenViscoelastic::seedBrain();
  EXPECT_DOUBLE_EQ(m.relaxation(0), 1.0);
  EXPECT_NEAR(m.gInfinity(), 0.185, 1e-12);
  EXPECT_NEAR(m.relaxation(1e6), 0.185, 1e-12);
  EXPECT_NEAR(m.relaxation(0.5), 1 - 0.45 * (1 - std::exp(-1.0)) - 0.365 * (1 - std::exp(-0.01)), 1e-12);
  EXPECT_NEAR(m.longTerm().shearModulus(), 842 * 0.185, 1e-9);
}

TEST(OgdenViscoelastic, StepStressIsGradientOfAlgorithmicEnergy) {
  const OgdenViscoelastic m = OgdenViscoelastic::seedBrain(0.45);
  for (double dt : {0.01, 0.3, 20.0}) {
    const OgdenViscoelastic::State s = loadedState(m, dt);
    for (const auto& [name, F] : testDeformations()) {
      const Eigen::Matrix3d C = F.transpose() * F;
      const Eigen::Matrix3d Sfd =
          fdStress([&](const Eigen::Matrix3d& c) { return m.algorithmicEnergy(c, s, dt); }, C);
      EXPECT_LT(relErr(m.stress(C, s, dt), Sfd, 842), 1e-7) << name << " dt " << dt;
      const Matrix6d Tfd = fdTangent([&](const Eigen::Matrix3d& c) { return m.stress(c, s, dt); }, C);
      EXPECT_LT(relErr(m.tangent(C, s, dt), Tfd, 842), 1e-6) << name << " dt " << dt;
    }
  }
}

TEST(OgdenViscoelastic, LimitsAreInstantaneousAndRelaxed) {
  const OgdenViscoelastic m = OgdenViscoelastic::seedBrain(0.45);
  const OgdenViscoelastic::State zero = OgdenViscoelastic::State::Zero();
  const Eigen::Matrix3d F = Eigen::Vector3d(0.8, 1.1, 1.15).asDiagonal();
  const Eigen::Matrix3d C = F.transpose() * F;
  EXPECT_LT(relErr(m.stress(C, zero, 1e-12), m.elastic.stress(C), 842), 1e-9);
  EXPECT_LT(relErr(m.stress(C, zero, 1e12), m.longTerm().stress(C), 842), 1e-9);
}

// The seed's tests: 13 mm tall samples compressed at 500, 5 and 0.005 mm/min.
TEST(OgdenViscoelastic, FasterLoadingIsStifferSeedSpeeds) {
  const OgdenViscoelastic m = OgdenViscoelastic::seedBrain(0.4999);
  const double speeds[3] = {500, 5, 0.005};
  std::vector<UniaxialPoint> curves[3];
  for (int i = 0; i < 3; ++i) curves[i] = uniaxialRamp(m, speeds[i], 13.0, 0.7, 300);
  for (std::size_t n = 10; n < curves[0].size(); n += 10) {
    // compression: more negative nominal stress = stiffer
    EXPECT_LT(curves[0][n].nominalStress, curves[1][n].nominalStress) << "stretch " << curves[0][n].stretch;
    EXPECT_LT(curves[1][n].nominalStress, curves[2][n].nominalStress) << "stretch " << curves[0][n].stretch;
  }
  std::printf("Ogden viscoelastic uniaxial compression, 13 mm sample (nominal stress, Pa):\n");
  std::printf("  stretch   500 mm/min   5 mm/min   0.005 mm/min   fast/slow\n");
  for (std::size_t n = 30; n < curves[0].size(); n += 30)
    std::printf("  %6.3f   %10.1f   %8.1f   %12.2f   %8.2f\n", curves[0][n].stretch, curves[0][n].nominalStress,
                curves[1][n].nominalStress, curves[2][n].nominalStress,
                curves[0][n].nominalStress / curves[2][n].nominalStress);
  const std::size_t at08 = 200;  // λ = 0.8
  const double ratio = curves[0][at08].nominalStress / curves[2][at08].nominalStress;
  std::printf("fast/slow stress ratio at stretch 0.8: %.2f (seed Fig. 3: about 10; bound 1/g_inf = %.2f)\n", ratio,
              1 / m.gInfinity());
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 1 / m.gInfinity());
}

TEST(OgdenViscoelastic, RejectsBadPronyTerms) {
  const auto msg = [](auto&& f) { return test::inputErrorMessage(f); };
  const Ogden o({{842, -4.7}}, 4e4);
  EXPECT_NE(msg([&] { OgdenViscoelastic(o, {{0.6, 0.5}, {0.5, 50}}); }).find("'g'"), std::string::npos);
  EXPECT_NE(msg([&] { OgdenViscoelastic(o, {{0.2, 0.0}}); }).find("'tau[0]'"), std::string::npos);
  EXPECT_NE(msg([&] { OgdenViscoelastic(o, {{0.1, 1}, {-0.2, 1}}); }).find("'g[1]'"), std::string::npos);
  EXPECT_NE(msg([] { OgdenViscoelastic::seedBrain(0.5); }).find("'nu'"), std::string::npos);
}
