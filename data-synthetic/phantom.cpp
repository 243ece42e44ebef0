#include "phantom.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/error.h"

namespace brainshift {
namespace {

using V3 = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

// ---- anatomy constants, mm, in the local frame p = x - kPhantomBrainCentre (LPS axes) ----
constexpr double kHalfWidth = 71.0;     // L-R semi-axis before the shape factors below
constexpr double kHalfLength = 85.0;    // A-P semi-axis (170 mm overall)
constexpr double kTopHeight = 62.0;     // superior semi-axis
constexpr double kBottomHeight = 66.0;  // inferior semi-axis, cut by the flat base
constexpr double kEgg = 0.06;           // wider posteriorly (parietal) than anteriorly
constexpr double kPetalia = 0.03;       // right-frontal / left-occipital bulge: L/R asymmetry
constexpr double kBaseZ = -48.0;        // flat base of the cerebrum
constexpr double kFrontalRise = 14.0;   // orbitofrontal base rises towards the frontal pole
constexpr double kBaseBlend = 10.0;     // rounding of the base edge
constexpr double kGyriWavelength = 22.0;
constexpr int kGyriWaves = 4;
constexpr double kGreyThickness = 3.0;  // cortical grey matter
constexpr double kFissureWidth = 3.0;   // interhemispheric fissure (CSF)
constexpr double kFissureDepth = 28.0;  // measured down from the top of the brain
constexpr double kCsfThickness = 3.0;
constexpr double kSkullThickness = 6.0;
constexpr double kBrainstemRadius = 12.0;
const V3 kBrainstemTop{0.0, 10.0, -30.0};  // top of the brainstem cylinder, inside the cerebrum
const V3 kBrainstemAxis = V3(0.0, 0.2, -1.0).normalized();  // runs down and slightly back
constexpr double kBiasWavelength = 300.0;
const V3 kTiltAxis = V3(1.0, 2.0, 3.0).normalized();  // fixed oblique axis of tiltDeg

// Lateral ventricle of the left side (x > 0) as a tree of round cones; mirrored for the
// right. Radii >= 5 mm so every part is >= 10 mm thick (a 3 mm tet mesh resolves it).
struct VentricleNode { V3 p; double r; };
const VentricleNode kVentricle[] = {
    {{10.0, -34.0, 6.0}, 5.5},   // 0 frontal horn tip
    {{12.0, -15.0, 16.0}, 6.0},  // 1 body, front
    {{15.0, 10.0, 17.0}, 6.0},   // 2 body, back
    {{24.0, 28.0, 8.0}, 7.0},    // 3 atrium (trigone)
    {{20.0, 48.0, 6.0}, 5.0},    // 4 occipital horn tip
    {{30.0, 22.0, -10.0}, 5.5},  // 5 temporal horn, upper
    {{32.0, 0.0, -20.0}, 5.0},   // 6 temporal horn tip (the "C" closes forward)
};
constexpr int kVentricleEdges[][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {3, 5}, {5, 6}};

// Intensities (T1-like, white matter ~1000).
constexpr double kT1White = 1000, kT1Grey = 650, kT1Csf = 180, kT1Tumour = 480,
                 kT1Rim = 1150, kT1Skull = 90, kT1Brainstem = 950;

// ---- counter-based random numbers: identical whatever the thread count ----
std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double uniform01(std::uint64_t h) { return ((h >> 11) + 0.5) * 0x1.0p-53; }  // (0,1)

double gaussian(std::uint64_t stream, std::uint64_t n) {  // Box–Muller on two hashes
  const double u1 = uniform01(splitmix64(stream + 2 * n));
  const double u2 = uniform01(splitmix64(stream + 2 * n + 1));
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

struct Wave { V3 k; double phase; };

std::vector<Wave> randomWaves(std::uint64_t stream, int count, double wavelength) {
  std::vector<Wave> w;
  for (int i = 0; i < count; ++i) {
    const double cz = 2.0 * uniform01(splitmix64(stream + 3 * i)) - 1.0;
    const double az = 2.0 * kPi * uniform01(splitmix64(stream + 3 * i + 1));
    const double sz = std::sqrt(1.0 - cz * cz);
    const V3 dir(sz * std::cos(az), sz * std::sin(az), cz);
    w.push_back({dir * (2.0 * kPi / wavelength), 2.0 * kPi * uniform01(splitmix64(stream + 3 * i + 2))});
  }
  return w;
}
double waveSum(const std::vector<Wave>& w, const V3& p) {  // smooth, in (-1, 1)
  double s = 0;
  for (const Wave& x : w) s += std::cos(x.k.dot(p) + x.phase);
  return std::tanh(s / std::sqrt(0.5 * w.size()));  // sum has unit variance; tanh keeps it smooth
}

double smax(double a, double b, double k) {  // polynomial smooth maximum (rounded edge)
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::max(a, b) + 0.25 * k * h * h;
}

// Signed distance to a round cone from a (radius ra) to b (radius rb); approximate for ra != rb.
double roundCone(const V3& p, const V3& a, double ra, const V3& b, double rb) {
  const V3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - a - t * ab).norm() - (ra + t * (rb - ra));
}

// The anatomy as implicit functions of the local point p (negative = inside).
struct Anatomy {
  std::vector<Wave> gyri, bias;
  double gyriDepth = 0;
  V3 tumour;  // local centre
  double tumourR = 0, rim = 0;

  // Approximate signed distance to the smooth outer brain surface (no sulci, no fissure).
  double envelope(const V3& p) const {
    const double yn = p.y() / kHalfLength;
    const double side = p.x() < 0 ? -yn : yn;  // right frontal / left occipital petalia
    const V3 r(kHalfWidth * (1 + kEgg * yn) * (1 + kPetalia * side), kHalfLength,
               p.z() > 0 ? kTopHeight : kBottomHeight);
    const double k0 = p.cwiseQuotient(r).norm();
    const double k1 = p.cwiseQuotient(r.cwiseProduct(r)).norm();
    const double ell = k1 > 1e-9 ? k0 * (k0 - 1.0) / k1 : -r.minCoeff();
    const double rise = std::clamp((-p.y() - 15.0) / 70.0, 0.0, 1.0);
    return smax(ell, kBaseZ + kFrontalRise * rise * rise - p.z(), kBaseBlend);
  }
  // Parenchyma boundary: envelope deepened by the sulci, cut by the midline fissure.
  // `env` is envelope(p); sulci only matter near the surface, so the cosines are skipped elsewhere.
  double brain(const V3& p, double env) const {
    double f = env;
    if (gyriDepth > 0 && env > -(gyriDepth + kGreyThickness + 1) && env < 0)
      f += gyriDepth * 0.5 * (1.0 + waveSum(gyri, p));
    const double yn = p.y() / kHalfLength;
    const double top = kTopHeight * std::sqrt(std::max(0.0, 1.0 - yn * yn));
    const double fissure = std::max(std::abs(p.x()) - 0.5 * kFissureWidth, top - kFissureDepth - p.z());
    return std::max(f, -fissure);
  }
  double ventricles(const V3& p) const {
    const V3 q(std::abs(p.x()), p.y(), p.z());  // mirror: both sides share the shape
    if (q.x() > 45 || q.y() < -45 || q.y() > 60 || q.z() < -32 || q.z() > 30) return 1e9;
    double d = 1e9;
    for (const auto& e : kVentricleEdges) {
      const VentricleNode &a = kVentricle[e[0]], &b = kVentricle[e[1]];
      d = std::min(d, roundCone(q, a.p, a.r, b.p, b.r));
    }
    return d;
  }
  // Distance from the brainstem axis (rho) and position along it below its top (along).
  void brainstem(const V3& p, double& rho, double& along) const {
    const V3 q = p - kBrainstemTop;
    along = q.dot(kBrainstemAxis);
    rho = (q - along * kBrainstemAxis).norm();
  }

  Label label(const V3& p, double& t1Clean) const {
    const double env = envelope(p);
    double rho, along;
    brainstem(p, rho, along);
    const bool belowTop = along >= 0;
    if (env > kCsfThickness + kSkullThickness && !(belowTop && rho <= kBrainstemRadius + kCsfThickness)) {
      t1Clean = 0;
      return kBackground;
    }
    const double dt = (p - tumour).norm();
    if (dt <= tumourR) {
      t1Clean = dt > tumourR - rim ? kT1Rim : kT1Tumour;
      return kTumour;
    }
    if (ventricles(p) <= 0) { t1Clean = kT1Csf; return kVentricles; }
    if (belowTop && rho <= kBrainstemRadius) { t1Clean = kT1Brainstem; return kBrainstem; }
    const double b = brain(p, env);
    if (b < 0) { t1Clean = b > -kGreyThickness ? kT1Grey : kT1White; return kParenchyma; }
    // The CSF sleeve around the brainstem comes before the skull: that is the foramen.
    if (env <= kCsfThickness || (belowTop && rho <= kBrainstemRadius + kCsfThickness)) {
      t1Clean = kT1Csf;
      return kCsf;
    }
    t1Clean = kT1Skull;
    return kSkull;
  }
};

std::string vec(const V3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

void require(bool ok, const std::string& option, const std::string& what) {
  if (!ok) throw InputError("PhantomOptions." + option + ": " + what);
}

// Tumour must lie in the parenchyma: every point of its surface inside the brain
// (the brain's exterior is connected, so the interior is then brain too) and clear of
// the ventricles and the brainstem.
void checkTumour(const Anatomy& a, const PhantomOptions& o) {
  const std::string where = "tumour sphere (centre " + vec(o.tumourCentre) + " mm LPS, diameter " +
                            std::to_string(o.tumourDiameter) + " mm) ";
  const int n = 4000;  // Fibonacci sphere: ~1.3 mm between samples for the default tumour
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z);
    const double phi = i * kPi * (3.0 - std::sqrt(5.0));
    const V3 p = a.tumour + a.tumourR * V3(r * std::cos(phi), r * std::sin(phi), z);
    require(a.brain(p, a.envelope(p)) < 0, "tumourCentre/tumourDiameter",
            where + "reaches outside the brain parenchyma (at " + vec(p + kPhantomBrainCentre) + ")");
  }
  require(a.ventricles(a.tumour) > a.tumourR, "tumourCentre/tumourDiameter", where + "overlaps the ventricles");
  double rho, along;
  a.brainstem(a.tumour, rho, along);
  require(rho > kBrainstemRadius + a.tumourR || along < -a.tumourR, "tumourCentre/tumourDiameter",
          where + "overlaps the brainstem");
}

// Grid covering the head (skull + margin) in the rotated frame; the brainstem is cut by
// its bottom. The head's extent along each grid axis comes from a coarse sampling of the
// envelope, padded by one sampling step so that it is conservative.
ImageGeometry headGrid(const Anatomy& an, const PhantomOptions& o) {
  ImageGeometry g;
  g.direction = Eigen::AngleAxisd(o.tiltDeg * kPi / 180.0, kTiltAxis).toRotationMatrix();
  if (o.tiltDeg == 0.0) g.direction.setIdentity();  // exactly, not to rounding
  g.spacing.setConstant(o.spacing);
  const double h = 2.0, outer = kCsfThickness + kSkullThickness;
  V3 lo = V3::Constant(1e9), hi = V3::Constant(-1e9);
  for (double z = kBaseZ - 20; z <= kTopHeight + 20; z += h)
    for (double y = -kHalfLength - 20; y <= kHalfLength + 20; y += h)
      for (double x = -kHalfWidth * 1.2 - 20; x <= kHalfWidth * 1.2 + 20; x += h) {
        const V3 p(x, y, z);
        if (an.envelope(p) > outer) continue;
        const V3 q = g.direction.transpose() * p;
        lo = lo.cwiseMin(q);
        hi = hi.cwiseMax(q);
      }
  lo.array() -= o.margin + h;
  hi.array() += o.margin + h;
  V3 start;
  for (int m = 0; m < 3; ++m) {
    const double n = std::ceil((hi[m] - lo[m]) / o.spacing) + 1;
    require(n < 1e5, "spacing", "too small, grid would have " + std::to_string(n) + " voxels per axis");
    g.size[m] = static_cast<int>(n);
    start[m] = lo[m] - 0.5 * ((n - 1) * o.spacing - (hi[m] - lo[m]));  // centre the grid on the head
  }
  g.origin = kPhantomBrainCentre + g.direction * start;
  return g;
}

}  // namespace

PhantomCase makePhantom(const PhantomOptions& o) {
  require(std::isfinite(o.spacing) && o.spacing > 0, "spacing", "must be > 0 mm, got " + std::to_string(o.spacing));
  require(std::isfinite(o.tumourDiameter) && o.tumourDiameter > 0, "tumourDiameter",
          "must be > 0 mm, got " + std::to_string(o.tumourDiameter));
  require(o.tumourCentre.allFinite(), "tumourCentre", "must be finite");
  require(std::isfinite(o.enhancingRim) && o.enhancingRim >= 0, "enhancingRim", "must be >= 0 mm");
  require(std::isfinite(o.tiltDeg), "tiltDeg", "must be finite");
  require(std::isfinite(o.gyriDepth) && o.gyriDepth >= 0 && o.gyriDepth <= 8, "gyriDepth",
          "must be in [0, 8] mm, got " + std::to_string(o.gyriDepth));
  require(std::isfinite(o.margin) && o.margin >= 0, "margin", "must be >= 0 mm");
  require(std::isfinite(o.noiseSigma) && o.noiseSigma >= 0, "noiseSigma", "must be >= 0");
  require(std::isfinite(o.biasAmplitude) && o.biasAmplitude >= 0 && o.biasAmplitude < 1, "biasAmplitude",
          "must be in [0, 1), got " + std::to_string(o.biasAmplitude));

  // Independent streams per use, so e.g. the gyri do not change when noise is retuned.
  const std::uint64_t s = splitmix64(o.seed);
  Anatomy a;
  a.gyri = randomWaves(splitmix64(s ^ 0x67797269ull), kGyriWaves, kGyriWavelength);
  a.bias = randomWaves(splitmix64(s ^ 0x62696173ull), 2, kBiasWavelength);
  const std::uint64_t noiseStream = splitmix64(s ^ 0x6e6f6973ull);
  a.gyriDepth = o.gyriDepth;
  a.tumour = o.tumourCentre - kPhantomBrainCentre;
  a.tumourR = 0.5 * o.tumourDiameter;
  a.rim = o.enhancingRim;
  checkTumour(a, o);

  PhantomCase c;
  c.labels.geometry = c.t1.geometry = headGrid(a, o);
  const ImageGeometry& g = c.labels.geometry;
  require(g.voxelCount() < (std::size_t{1} << 31), "spacing", "too small: " + std::to_string(g.voxelCount()) + " voxels");
  c.labels.data.resize(g.voxelCount());
  c.t1.data.resize(g.voxelCount());
  const Eigen::Matrix3d step = g.direction * g.spacing.asDiagonal();
  const V3 start = g.origin - kPhantomBrainCentre;

#pragma omp parallel for collapse(2) schedule(dynamic, 4)
  for (int k = 0; k < g.size[2]; ++k) {
    for (int j = 0; j < g.size[1]; ++j) {
      for (int i = 0; i < g.size[0]; ++i) {
        const V3 p = start + step * V3(i, j, k);
        const std::size_t n = g.linear(i, j, k);
        double clean;
        c.labels.data[n] = a.label(p, clean);
        if (clean > 0 && o.biasAmplitude > 0) clean *= 1.0 + o.biasAmplitude * waveSum(a.bias, p);
        // Noise is added after the bias: the receiver noise of MRI is not modulated by coil gain.
        const double noise = o.noiseSigma > 0 ? o.noiseSigma * gaussian(noiseStream, n) : 0.0;
        c.t1.data[n] = static_cast<float>(clean + noise);
      }
    }
  }
  return c;
}

std::string labelName(Label l) {
  switch (l) {
    case kBackground: return "background";
    case kParenchyma: return "parenchyma";
    case kVentricles: return "ventricles";
    case kTumour: return "tumour";
    case kBrainstem: return "brainstem";
    case kCsf: return "csf";
    case kSkull: return "skull";
  }
  return "label" + std::to_string(l);
}

std::array<unsigned char, 3> labelColor(Label l) {
  switch (l) {
    case kParenchyma: return {250, 250, 225};  // white matter
    case kVentricles: return {88, 106, 215};   // lateral ventricle
    case kTumour: return {144, 238, 144};      // mass
    case kBrainstem: return {119, 159, 176};
    case kCsf: return {85, 188, 255};          // cerebro-spinal fluid
    case kSkull: return {241, 214, 145};       // bone
    default: return {128, 128, 128};
  }
}

}  // namespace brainshift
