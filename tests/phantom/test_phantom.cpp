// Tests of the synthetic brain phantom: determinism, anatomy sizes and placement in LPS,
// grid independence (tilt), patient-right tumour, option errors, brainstem exit/foramen,
// T1 contrast, bias and noise.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <map>
#include <queue>
#include <random>

#include "core/error.h"
#include "phantom.h"

using namespace brainshift;
using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

const PhantomCase& defaultCase() {  // the default 1 mm case is shared by several tests
  static const PhantomCase c = makePhantom(PhantomOptions{});
  return c;
}

PhantomOptions coarse(double spacing = 2.0) {
  PhantomOptions o;
  o.spacing = spacing;
  return o;
}

// Calls f(i, j, k, linear index, LPS point) for every voxel.
template <class F>
void forEachVoxel(const ImageGeometry& g, F f) {
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        f(i, j, k, g.linear(i, j, k), g.indexToPhysical(Vector3d(i, j, k)));
}

struct LabelStats {
  double volumeMl = 0;
  Vector3d centroid = Vector3d::Zero();
  Vector3d lo = Vector3d::Constant(1e9), hi = Vector3d::Constant(-1e9);
};

std::map<Label, LabelStats> labelStats(const LabelImage& img) {
  std::map<Label, LabelStats> s;
  std::map<Label, std::size_t> n;
  forEachVoxel(img.geometry, [&](int, int, int, std::size_t idx, const Vector3d& x) {
    LabelStats& st = s[img.data[idx]];
    ++n[img.data[idx]];
    st.centroid += x;
    st.lo = st.lo.cwiseMin(x);
    st.hi = st.hi.cwiseMax(x);
  });
  for (auto& [l, st] : s) {
    st.volumeMl = n[l] * img.geometry.voxelVolume() / 1000.0;
    st.centroid /= static_cast<double>(n[l]);
  }
  return s;
}

Label labelAt(const LabelImage& img, const Vector3d& x) {  // nearest voxel, 0 outside
  const auto& g = img.geometry;
  const Vector3d c = g.physicalToIndex(x).array().round();
  for (int m = 0; m < 3; ++m)
    if (c[m] < 0 || c[m] >= g.size[m]) return kBackground;
  return img.data[g.linear(int(c[0]), int(c[1]), int(c[2]))];
}

bool isBrain(Label l) { return l == kParenchyma || l == kVentricles || l == kTumour; }

}  // namespace

TEST(Phantom, SameSeedGivesIdenticalCaseOtherSeedDifferentT1) {
  const PhantomCase a = makePhantom(coarse()), b = makePhantom(coarse());
  ASSERT_EQ(a.labels.data.size(), b.labels.data.size());
  EXPECT_EQ(a.labels.data, b.labels.data);
  EXPECT_EQ(0, std::memcmp(a.t1.data.data(), b.t1.data.data(), a.t1.data.size() * sizeof(float)));

  PhantomOptions o = coarse();
  o.seed = 2;
  const PhantomCase c = makePhantom(o);
  ASSERT_EQ(a.t1.data.size(), c.t1.data.size());
  std::size_t differ = 0;
  for (std::size_t n = 0; n < a.t1.data.size(); ++n) differ += a.t1.data[n] != c.t1.data[n];
  EXPECT_GT(differ, a.t1.data.size() * 9 / 10);  // fresh noise nearly everywhere
  EXPECT_NE(a.labels.data, c.labels.data);        // the gyri pattern moves too
}

TEST(Phantom, IndependentOfThreadCount) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const PhantomCase one = makePhantom(coarse());
  omp_set_num_threads(3);
  const PhantomCase three = makePhantom(coarse());
  omp_set_num_threads(saved);
  EXPECT_EQ(one.labels.data, three.labels.data);
  EXPECT_EQ(0, std::memcmp(one.t1.data.data(), three.t1.data.data(), one.t1.data.size() * sizeof(float)));
}

TEST(Phantom, EveryLabelPresentWithPlausibleVolume) {
  const PhantomCase& c = defaultCase();
  const auto& g = c.labels.geometry;
  EXPECT_LT(g.voxelCount(), 7'000'000u);
  EXPECT_EQ(g.spacing, Vector3d::Ones());
  EXPECT_TRUE(g.direction.isIdentity(0.0));
  auto s = labelStats(c.labels);
  for (const auto& [l, st] : s) EXPECT_LE(l, kSkull) << "unexpected label " << l;
  for (Label l = kParenchyma; l <= kSkull; ++l) ASSERT_TRUE(s.count(l)) << labelName(l) << " missing";

  EXPECT_GT(s[kParenchyma].volumeMl, 1000.0);
  EXPECT_LT(s[kParenchyma].volumeMl, 1500.0);
  const double d = PhantomOptions{}.tumourDiameter;
  EXPECT_NEAR(s[kTumour].volumeMl, kPi * d * d * d / 6.0 / 1000.0, 0.02 * kPi * d * d * d / 6.0 / 1000.0);
  EXPECT_GT(s[kVentricles].volumeMl, 15.0);   // adult lateral ventricles: ~10–40 mL
  EXPECT_LT(s[kVentricles].volumeMl, 50.0);
  EXPECT_GT(s[kBrainstem].volumeMl, 8.0);     // >= 12 mm radius over a few cm
  EXPECT_GT(s[kCsf].volumeMl, 150.0);         // 3 mm shell over ~600 cm² plus fissure and sulci
  EXPECT_GT(s[kSkull].volumeMl, 300.0);       // 6 mm shell
}

TEST(Phantom, BrainHasHumanSizeAndIsNotAtTheOrigin) {
  const PhantomCase& c = defaultCase();
  LabelStats brain;  // cerebrum = parenchyma + ventricles + tumour
  std::size_t n = 0;
  forEachVoxel(c.labels.geometry, [&](int, int, int, std::size_t idx, const Vector3d& x) {
    if (!isBrain(c.labels.data[idx])) return;
    brain.lo = brain.lo.cwiseMin(x);
    brain.hi = brain.hi.cwiseMax(x);
    brain.centroid += x;
    ++n;
  });
  const Vector3d extent = brain.hi - brain.lo;
  EXPECT_NEAR(extent.x(), 140.0, 10.0);  // L-R
  EXPECT_NEAR(extent.y(), 170.0, 10.0);  // A-P
  EXPECT_NEAR(extent.z(), 110.0, 10.0);  // S-I
  brain.centroid /= double(n);
  EXPECT_LT((brain.centroid - kPhantomBrainCentre).norm(), 10.0);
  EXPECT_GT(brain.centroid.norm(), 20.0) << "an origin-at-brain-centre case hides origin bugs";
  EXPECT_GT(c.labels.geometry.origin.norm(), 50.0);
}

TEST(Phantom, TiltedGridSamplesTheSameAnatomy) {
  const PhantomOptions o;
  PhantomOptions ot;
  ot.tiltDeg = 20.0;
  const PhantomCase& flat = defaultCase();
  const PhantomCase tilt = makePhantom(ot);
  const Eigen::Matrix3d& R = tilt.labels.geometry.direction;
  EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(R).angle() * 180.0 / kPi, 20.0, 1e-9);
  EXPECT_EQ(tilt.t1.geometry.direction, R);
  EXPECT_EQ(tilt.t1.geometry.origin, tilt.labels.geometry.origin);

  auto a = labelStats(flat.labels), b = labelStats(tilt.labels);
  EXPECT_LT((a[kTumour].centroid - o.tumourCentre).norm(), o.spacing);
  EXPECT_LT((b[kTumour].centroid - o.tumourCentre).norm(), o.spacing);
  EXPECT_NEAR(b[kVentricles].volumeMl, a[kVentricles].volumeMl, 0.02 * a[kVentricles].volumeMl);
  EXPECT_NEAR(b[kParenchyma].volumeMl, a[kParenchyma].volumeMl, 0.01 * a[kParenchyma].volumeMl);
  EXPECT_NEAR(b[kTumour].volumeMl, a[kTumour].volumeMl, 0.02 * a[kTumour].volumeMl);
  // (Not the brainstem: the field of view cuts it, and a tilted one cuts it elsewhere.)
  for (Label l : {kParenchyma, kVentricles, kCsf, kSkull}) {
    EXPECT_LT((b[l].centroid - a[l].centroid).norm(), 1.5) << labelName(l);
  }

  // Same physical points, same labels (up to boundary voxels).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int agree = 0, total = 20000;
  for (int t = 0; t < total; ++t) {
    const Vector3d x = a[kSkull].lo + (a[kSkull].hi - a[kSkull].lo).cwiseProduct(Vector3d(u(rng), u(rng), u(rng)));
    agree += labelAt(flat.labels, x) == labelAt(tilt.labels, x);
  }
  EXPECT_GT(agree, 0.95 * total);
}

TEST(Phantom, TumourIsOnPatientRightAndMovesWithTheOption) {
  const PhantomCase& c = defaultCase();
  auto s = labelStats(c.labels);
  EXPECT_LT(s[kTumour].centroid.x(), 0.0);  // LPS: x < 0 is patient right
  EXPECT_LT(s[kTumour].hi.x(), kPhantomBrainCentre.x());  // wholly in the right hemisphere
  EXPECT_LT(s[kTumour].centroid.y(), kPhantomBrainCentre.y() - 20.0);  // frontal (anterior = -y)

  // Mirroring about the midline must be detectable: the tumour's mirror image is not tumour.
  int same = 0, total = 0;
  forEachVoxel(c.labels.geometry, [&](int, int, int, std::size_t idx, const Vector3d& x) {
    if (c.labels.data[idx] != kTumour) return;
    const Vector3d m(2.0 * kPhantomBrainCentre.x() - x.x(), x.y(), x.z());
    same += labelAt(c.labels, m) == kTumour;
    ++total;
  });
  EXPECT_EQ(same, 0);
  EXPECT_GT(total, 10000);

  // A tumour mirrored to the left hemisphere lands where asked.
  PhantomOptions o = coarse(1.5);
  o.tumourCentre.x() = 2.0 * kPhantomBrainCentre.x() - o.tumourCentre.x();
  o.tumourDiameter = 20.0;
  o.tiltDeg = 20.0;
  auto t = labelStats(makePhantom(o).labels);
  EXPECT_LT((t[kTumour].centroid - o.tumourCentre).norm(), o.spacing);
  EXPECT_GT(t[kTumour].lo.x(), kPhantomBrainCentre.x());
}

TEST(Phantom, BadOptionsThrowInputErrorNamingTheOption) {
  auto expectError = [](PhantomOptions o, const std::string& name) {
    try {
      makePhantom(o);
      ADD_FAILURE() << "no error for bad " << name;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  };
  PhantomOptions o;
  o.spacing = 0.0;
  expectError(o, "spacing");
  o.spacing = -1.0;
  expectError(o, "spacing");
  o.spacing = std::nan("");
  expectError(o, "spacing");
  o = {};
  o.tumourDiameter = 0.0;
  expectError(o, "tumourDiameter");
  o.tumourDiameter = -3.0;
  expectError(o, "tumourDiameter");
  o.tumourDiameter = 90.0;  // cannot fit
  expectError(o, "tumourDiameter");
  o = {};
  o.tumourCentre = Vector3d(200.0, 0.0, 0.0);  // outside the head
  expectError(o, "tumourCentre");
  o.tumourCentre = kPhantomBrainCentre + Vector3d(-60.0, 0.0, 10.0);  // pokes through the cortex
  expectError(o, "tumourCentre");
  o.tumourCentre = kPhantomBrainCentre + Vector3d(0.0, 0.0, 45.0);  // straddles the midline fissure
  expectError(o, "tumourCentre");
  o.tumourCentre = kPhantomBrainCentre + Vector3d(-12.0, -10.0, 16.0);  // in a ventricle
  expectError(o, "tumourCentre");
  o.tumourCentre = kPhantomBrainCentre + Vector3d(0.0, 10.0, -20.0);  // on the brainstem's top
  o.tumourDiameter = 20.0;
  expectError(o, "tumourCentre");
  o = {};
  o.noiseSigma = -1.0;
  expectError(o, "noiseSigma");
  o = {};
  o.biasAmplitude = 1.0;
  expectError(o, "biasAmplitude");
  o = {};
  o.gyriDepth = -1.0;
  expectError(o, "gyriDepth");
  o = {};
  o.tiltDeg = INFINITY;
  expectError(o, "tiltDeg");
  o = {};
  o.margin = -1.0;
  expectError(o, "margin");
  o = {};
  o.enhancingRim = -1.0;
  expectError(o, "enhancingRim");
}

TEST(Phantom, BrainstemLeavesThroughTheBottomAndTheSkullHasAForamen) {
  const PhantomCase& c = defaultCase();
  const auto& g = c.labels.geometry;
  ASSERT_TRUE(g.direction.isIdentity(0.0));  // so k = 0 is the physically lowest slab
  auto countIn = [&](int k, Label l) {
    int n = 0;
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) n += c.labels.data[g.linear(i, j, k)] == l;
    return n;
  };
  EXPECT_GT(countIn(0, kBrainstem), 0.8 * kPi * 12.0 * 12.0);  // the ~12 mm radius cylinder is cut there
  EXPECT_EQ(countIn(0, kSkull), 0);
  EXPECT_EQ(countIn(0, kParenchyma), 0);

  // In every slab where the skull base and the brainstem coexist, no skull lies within
  // the brainstem radius of the brainstem's centre: the foramen.
  int crossing = 0, inForamen = 0;
  for (int k = 0; k < g.size[2]; ++k) {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    int n = 0;
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        if (c.labels.data[g.linear(i, j, k)] == kBrainstem) {
          centre += Eigen::Vector2d(i, j);
          ++n;
        }
    if (n == 0 || countIn(k, kSkull) == 0 || countIn(k, kParenchyma) > 0) continue;
    ++crossing;
    centre /= n;
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        inForamen += c.labels.data[g.linear(i, j, k)] == kSkull && (Eigen::Vector2d(i, j) - centre).norm() <= 12.0;
  }
  EXPECT_EQ(inForamen, 0);
  EXPECT_GE(crossing, 3);  // the brainstem passes through the skull layer
}

TEST(Phantom, SkullClosesEverywhereButTheForamenAndFitsTheFieldOfView) {
  const PhantomCase& c = defaultCase();
  const auto& g = c.labels.geometry;
  const auto& L = c.labels.data;
  // Faces: background only, except the bottom one where the brainstem and its CSF exit.
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const bool side = i == 0 || j == 0 || i == g.size[0] - 1 || j == g.size[1] - 1 || k == g.size[2] - 1;
        const Label l = L[g.linear(i, j, k)];
        if (side) {
          ASSERT_EQ(l, kBackground) << i << " " << j << " " << k;
        }
        if (k == 0) {
          ASSERT_TRUE(l == kBackground || l == kBrainstem || l == kCsf) << i << " " << j;
        }
      }
  // Flood the background from the faces: it must reach all background (no pockets inside
  // the skull), and touch the brain's CSF/brainstem only below the brain.
  std::vector<char> seen(L.size(), 0);
  std::queue<std::array<int, 3>> q;
  for (int j = 0; j < g.size[1]; ++j)
    for (int i = 0; i < g.size[0]; ++i)
      if (L[g.linear(i, j, g.size[2] - 1)] == kBackground) {
        q.push({i, j, g.size[2] - 1});
        seen[g.linear(i, j, g.size[2] - 1)] = 1;
      }
  double brainBottom = 1e9;
  forEachVoxel(g, [&](int, int, int, std::size_t n, const Vector3d& x) {
    if (isBrain(L[n])) brainBottom = std::min(brainBottom, x.z());
  });
  std::size_t reached = 0, contactsAbove = 0;
  while (!q.empty()) {
    const auto v = q.front();
    q.pop();
    ++reached;
    for (int m = 0; m < 3; ++m)
      for (int s : {-1, 1}) {
        auto w = v;
        w[m] += s;
        if (w[m] < 0 || w[m] >= g.size[m]) continue;
        const std::size_t n = g.linear(w[0], w[1], w[2]);
        if (L[n] == kBackground) {
          if (!seen[n]) {
            seen[n] = 1;
            q.push(w);
          }
        } else if (L[n] != kSkull &&
                   g.indexToPhysical(Vector3d(w[0], w[1], w[2])).z() >= brainBottom) {
          ++contactsAbove;
        }
      }
  }
  EXPECT_EQ(reached, std::size_t(std::count(L.begin(), L.end(), Label(kBackground))));
  EXPECT_EQ(contactsAbove, 0u);
}

TEST(Phantom, T1ContrastIsT1Like) {
  const PhantomCase& c = defaultCase();
  const auto& g = c.labels.geometry;
  const auto& L = c.labels.data;
  const PhantomOptions o;
  std::map<std::string, std::pair<double, double>> acc;  // sum, count
  auto add = [&](const std::string& k, double v) { acc[k].first += v, acc[k].second += 1; };
  double bg2 = 0;
  forEachVoxel(g, [&](int i, int j, int k, std::size_t n, const Vector3d&) {
    const double v = c.t1.data[n];
    switch (L[n]) {
      case kBackground:
        add("background", v);
        bg2 += v * v;
        break;
      case kParenchyma: {
        // Deep = 5 voxels from any non-parenchyma along the axes; cortex = next to CSF.
        bool deep = true, cortex = false;
        for (int m = 0; m < 3; ++m)
          for (int s : {-5, -1, 1, 5}) {
            std::array<int, 3> w{i, j, k};
            w[m] += s;
            const Label nl = L[g.linear(w[0], w[1], w[2])];
            deep = deep && nl == kParenchyma;
            cortex = cortex || (std::abs(s) == 1 && nl == kCsf);
          }
        if (deep) add("white", v);
        if (cortex) add("grey", v);
        break;
      }
      default: add(labelName(L[n]), v);
    }
  });
  auto mean = [&](const std::string& k) { return acc[k].first / acc[k].second; };
  EXPECT_GT(mean("white"), mean("grey") + 150.0);
  EXPECT_LT(mean("tumour"), mean("white") - 150.0);  // intermediate, even with its bright rim
  EXPECT_GT(mean("tumour"), mean("csf") + 150.0);
  EXPECT_GT(mean("white"), mean("brainstem") - 100.0);
  EXPECT_NEAR(mean("csf"), mean("ventricles"), 30.0);
  EXPECT_LT(mean("skull"), mean("grey") - 300.0);
  EXPECT_NEAR(mean("background"), 0.0, 0.5);
  EXPECT_NEAR(std::sqrt(bg2 / acc["background"].second), o.noiseSigma, 0.02 * o.noiseSigma);
}

TEST(Phantom, BiasFieldIsSmoothAndMultiplicative) {
  PhantomOptions flat = coarse(), biased = coarse();
  flat.noiseSigma = biased.noiseSigma = 0.0;
  flat.biasAmplitude = 0.0;
  const PhantomCase a = makePhantom(flat), b = makePhantom(biased);
  ASSERT_EQ(a.labels.data, b.labels.data);  // the bias touches intensities only
  const auto& g = a.t1.geometry;
  double lo = 10, hi = 0, maxStep = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i + 1 < g.size[0]; ++i) {
        const std::size_t n = g.linear(i, j, k);
        if (a.t1.data[n] == 0) {
          EXPECT_EQ(b.t1.data[n], 0.0f);
          continue;
        }
        const double r = b.t1.data[n] / a.t1.data[n];
        lo = std::min(lo, r), hi = std::max(hi, r);
        if (a.t1.data[n + 1] != 0) maxStep = std::max(maxStep, std::abs(b.t1.data[n + 1] / a.t1.data[n + 1] - r));
      }
  EXPECT_GE(lo, 1.0 - biased.biasAmplitude - 1e-6);
  EXPECT_LE(hi, 1.0 + biased.biasAmplitude + 1e-6);
  EXPECT_GT(hi - lo, 0.5 * biased.biasAmplitude);  // it does vary across the head
  EXPECT_LT(maxStep, 0.02);                          // per 2 mm voxel: smooth
}

TEST(Phantom, LabelNamesAndColours) {
  EXPECT_EQ(labelName(kParenchyma), "parenchyma");
  EXPECT_EQ(labelName(kVentricles), "ventricles");
  EXPECT_EQ(labelName(kTumour), "tumour");
  EXPECT_EQ(labelName(kBrainstem), "brainstem");
  EXPECT_EQ(labelName(kCsf), "csf");
  EXPECT_EQ(labelName(kSkull), "skull");
  EXPECT_EQ(labelName(42), "label42");
  for (Label a = kParenchyma; a <= kSkull; ++a)
    for (Label b = a + 1; b <= kSkull; ++b) EXPECT_NE(labelColor(a), labelColor(b)) << a << " " << b;
}
