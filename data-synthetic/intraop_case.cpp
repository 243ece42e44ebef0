#include "intraop_case.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>

#include "core/error.h"
#include "core/stopwatch.h"
#include "mesh/rigid_surface_aabb.h"
#include "warp/mesh_warp.h"
#include "warp/resample.h"
#include "warp/vacated_gap.h"

namespace brainshift {
namespace {


// Number of sub-slices per intraop slice: odd, so that one sub-slice sits at the slice centre.
int subSlices(double sliceSpacing, double preopSpacing) {
  const int n = std::max(1, static_cast<int>(std::ceil(sliceSpacing / preopSpacing - 1e-9)));
  return n % 2 ? n : n + 1;
}

// The intraop grid with each slice split into n sub-slices (same centre slice positions).
ImageGeometry fineGrid(const ImageGeometry& g, int axis, int n) {
  ImageGeometry f = g;
  f.spacing[axis] = g.spacing[axis] / n;
  f.size[axis] = g.size[axis] * n;
  f.origin = g.origin - g.direction.col(axis) * (f.spacing[axis] * (n - 1) / 2.0);
  return f;
}

// Index of the fine voxel at the centre of intraop voxel (i, j, k).
std::size_t centreVoxel(const ImageGeometry& f, int axis, int n, int i, int j, int k) {
  std::array<int, 3> ijk{i, j, k};
  ijk[axis] = ijk[axis] * n + (n - 1) / 2;
  return f.linear(ijk[0], ijk[1], ijk[2]);
}

// Coverage of the grid by the deformed and by the reference mesh, and the field itself,
// from two warps of a copy of the mesh translated by S: meshResamplingField gives
// d(x) = φ⁻¹(x) − x inside the deformed mesh and exactly 0 outside; with X' = X + S,
// u' = u − S the deformed nodes are unchanged and d' = d + S inside (S is far larger than
// any displacement), so inside ⇔ d' ≠ 0. With u' = −S the "deformed" mesh is the reference.
struct Coverage {
  DisplacementImage field;        // true resampling field (0 outside the deformed mesh; the vacated gap filled after)
  std::vector<char> deformed;     // voxel inside the deformed brain
  std::vector<char> reference;    // voxel inside the preop brain mesh
  int inverted = 0;
};
Coverage warpWithCoverage(const TetMesh& mesh, const Eigen::Matrix3Xd& u, const ImageGeometry& grid) {
  const Eigen::Vector3d S(64.0, 0.0, 0.0);  // a power of two: d + S loses < 1e-5 mm in float
  TetMesh shifted = mesh;
  shifted.X.colwise() += S;
  const Eigen::Matrix3Xd uVertices = u.leftCols(mesh.nodeCount());
  Coverage c;
  MeshWarpReport rep;
  c.field = meshResamplingField(shifted, uVertices.colwise() - S, grid, {}, &rep);
  c.inverted = rep.invertedTets;
  const DisplacementImage ref =
      meshResamplingField(shifted, Eigen::Matrix3Xd((-S).replicate(1, mesh.nodeCount())), grid);
  const Eigen::Vector3f Sf = S.cast<float>();
  const std::size_t nv = grid.voxelCount();
  c.deformed.assign(nv, 0);
  c.reference.assign(nv, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    c.reference[v] = (ref.data[v] - Sf).norm() < 0.5f * Sf.norm();
    if ((c.field.data[v] - Sf).norm() < 0.5f * Sf.norm()) {
      c.deformed[v] = 1;
      c.field.data[v] -= Sf;
    } else {
      c.field.data[v].setZero();
    }
  }
  return c;
}

// Volume-weighted centroids and volumes of each label's tets at positions x.
void meshCentroids(const TetMesh& mesh, const Eigen::Matrix3Xd& x, std::map<int, Eigen::Vector4d>& acc) {
  for (int t = 0; t < mesh.tetCount(); ++t) {
    const Eigen::Vector3d a = x.col(mesh.tets(0, t)), b = x.col(mesh.tets(1, t)), c = x.col(mesh.tets(2, t)),
                          d = x.col(mesh.tets(3, t));
    const double v = (b - a).dot((c - a).cross(d - a)) / 6.0;
    Eigen::Vector4d& s = acc[mesh.labels(t)];
    s.head<3>() += v * 0.25 * (a + b + c + d);
    s[3] += v;
  }
}

Eigen::Vector3d voxelCentroid(const LabelImage& img, Label l, std::size_t& count) {
  const auto& g = img.geometry;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  count = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        if (img.data[g.linear(i, j, k)] == l) {
          sum += Eigen::Vector3d(i, j, k);
          ++count;
        }
  return count ? g.indexToPhysical(sum / double(count)) : Eigen::Vector3d::Zero();
}

std::vector<StructureCog> structureCogs(const TruthSolution& truth, const LabelImage& preop, const LabelImage& intraop) {
  std::map<int, Eigen::Vector4d> ref, def;
  for (int l : {1, 2, 3, 4}) ref[l] = def[l] = Eigen::Vector4d::Zero();
  meshCentroids(truth.mesh, truth.mesh.X, ref);
  meshCentroids(truth.mesh, truth.mesh.X + truth.u.leftCols(truth.mesh.nodeCount()), def);
  std::vector<StructureCog> out;
  for (Label l : {kParenchyma, kVentricles, kTumour, kBrainstem}) {
    if (ref[l][3] <= 0) continue;
    StructureCog c;
    c.label = l;
    c.preopVolumeMm3 = ref[l][3];
    c.intraopVolumeMm3 = def[l][3];
    c.preopMesh = ref[l].head<3>() / ref[l][3];
    c.intraopMesh = def[l].head<3>() / def[l][3];
    std::size_t np = 0, ni = 0;
    c.preopImage = voxelCentroid(preop, l, np);
    c.intraopImage = voxelCentroid(intraop, l, ni);
    c.intraopImageFraction =
        np ? ni * intraop.geometry.voxelVolume() / (np * preop.geometry.voxelVolume()) : 0.0;
    out.push_back(c);
  }
  return out;
}

// Landmarks: random points in parenchyma/tumour tets, ≥ 5 mm inside the brain surface, ≥
// 12 mm apart, whose intraop position lies ≥ 3 mm inside the intraop grid. The first two
// go in the tumour (when it is meshed), the rest in the parenchyma, every other one within
// 45 mm of the craniotomy centre (where the shift is: far from it the brain barely moves).
std::vector<LandmarkPair> pickLandmarks(const TruthSolution& truth, const ImageGeometry& grid, int count,
                                        std::uint64_t seed) {
  const TetMesh& m = truth.mesh;
  std::vector<int> exteriorNodes;
  {
    std::vector<char> ext(m.nodeCount(), 0);
    for (Eigen::Index f = 0; f < m.facets.cols(); ++f)
      if (m.facetLabels(1, f) == 0)
        for (int c = 0; c < 3; ++c) ext[m.facets(c, f)] = 1;
    for (int v = 0; v < m.nodeCount(); ++v)
      if (ext[v]) exteriorNodes.push_back(v);
  }
  std::vector<int> tumourTets, parenchymaTets;
  for (int t = 0; t < m.tetCount(); ++t) {
    if (m.labels(t) == kTumour) tumourTets.push_back(t);
    if (m.labels(t) == kParenchyma) parenchymaTets.push_back(t);
  }
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 0x6c616e64ull);
  std::uniform_real_distribution<double> U(1e-12, 1.0);
  std::vector<LandmarkPair> out;
  const double margin = 3.0;
  for (int attempt = 0; attempt < 20000 && static_cast<int>(out.size()) < count; ++attempt) {
    const bool inTumour = out.size() < 2 && !tumourTets.empty() && count > 2;
    const std::vector<int>& pool = inTumour ? tumourTets : parenchymaTets;
    if (pool.empty()) break;
    const int t = pool[std::min<std::size_t>(pool.size() - 1, static_cast<std::size_t>(U(rng) * pool.size()))];
    Eigen::Vector4d b;
    for (int a = 0; a < 4; ++a) b[a] = -std::log(U(rng));  // uniform in the tet (Dirichlet(1,1,1,1))
    b /= b.sum();
    Eigen::Vector3d X = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) {
      X += b[a] * m.X.col(m.tets(a, t));
      x += b[a] * (m.X.col(m.tets(a, t)) + truth.u.col(m.tets(a, t)));
    }
    bool ok = !(out.size() % 2 == 0 && !inTumour && (X - truth.centre).norm() > 45.0);
    for (const auto& p : out) ok = ok && (p.preop - X).norm() >= 12.0;
    for (std::size_t k = 0; ok && k < exteriorNodes.size(); ++k) ok = (m.X.col(exteriorNodes[k]) - X).norm() >= 5.0;
    const Eigen::Vector3d ijk = grid.physicalToIndex(x);
    for (int a = 0; ok && a < 3; ++a)
      ok = ijk[a] * grid.spacing[a] >= margin && (grid.size[a] - 1 - ijk[a]) * grid.spacing[a] >= margin;
    if (!ok) continue;
    out.push_back({"L" + std::to_string(out.size() + 1), static_cast<Label>(m.labels(t)), X, x});
  }
  return out;
}

TriangleSurface exposedSurface(const TruthSolution& truth) {
  const TetMesh& m = truth.mesh;
  std::map<int, int> remap;
  TriangleSurface s;
  s.F.resize(3, static_cast<Eigen::Index>(truth.exposedFacets.size()));
  for (std::size_t k = 0; k < truth.exposedFacets.size(); ++k)
    for (int c = 0; c < 3; ++c) {
      auto [it, fresh] = remap.emplace(m.facets(c, truth.exposedFacets[k]), static_cast<int>(remap.size()));
      s.F(c, static_cast<Eigen::Index>(k)) = it->second;
    }
  s.V.resize(3, static_cast<Eigen::Index>(remap.size()));
  for (const auto& [v, i] : remap) s.V.col(i) = m.X.col(v) + truth.u.col(v);
  return s;
}

}  // namespace

ImageGeometry intraopGrid(const ImageGeometry& pre, const IntraopImagingOptions& im, const Eigen::Vector3d& axis) {
  ImageGeometry g;
  g.direction = pre.direction;
  g.spacing = pre.spacing;
  g.spacing[im.sliceAxis] = std::max(im.sliceSpacingMm, pre.spacing[im.sliceAxis]);
  // Work in the grid-aligned frame q = Dᵀ(x − preop origin), where the preop grid spans
  // [0, (size − 1) spacing] along each axis.
  const Eigen::Vector3d qc = pre.direction.transpose() * (kPhantomBrainCentre + im.fovShiftMm * axis.normalized() - pre.origin);
  Eigen::Vector3d start;
  for (int m = 0; m < 3; ++m) {
    const double lo = std::max(qc[m] - 0.5 * im.fovMm[m], 0.0);
    const double hi = std::min(qc[m] + 0.5 * im.fovMm[m], (pre.size[m] - 1) * pre.spacing[m]);
    if (hi - lo < 2 * g.spacing[m])
      throw InputError("IntraopOptions.imaging.fovMm/fovShiftMm: the field of view misses the preop grid along axis " +
                       std::to_string(m));
    g.size[m] = static_cast<int>(std::floor((hi - lo) / g.spacing[m] + 1e-9)) + 1;
    start[m] = 0.5 * (lo + hi) - 0.5 * (g.size[m] - 1) * g.spacing[m];
  }
  g.origin = pre.origin + pre.direction * start;
  return g;
}

IntraopCase makeIntraopCase(const PhantomOptions& po, const PhantomCase& preop, const IntraopOptions& o) {
  const auto t0 = Clock::now();
  validateIntraopOptions(o);
  IntraopCase ic;
  ic.options = o;
  ic.truth = solveTruth(preop.labels, o);
  const TruthSolution& truth = ic.truth;
  ic.timings.mesh = truth.meshSeconds;
  ic.timings.solve = secondsSince(t0) - truth.meshSeconds;

  // Warp on the fine intraop grid.
  const auto t1 = Clock::now();
  const IntraopImagingOptions& im = o.imaging;
  const int ax = im.sliceAxis;
  const ImageGeometry grid = intraopGrid(preop.labels.geometry, im, truth.axis);
  const int nsub = subSlices(grid.spacing[ax], preop.labels.geometry.spacing[ax]);
  const ImageGeometry fine = fineGrid(grid, ax, nsub);
  Coverage cov = warpWithCoverage(truth.mesh, truth.u, fine);
  ic.warpInvertedTets = cov.inverted;
  // The gap the brain left resamples from just outside the preop brain, as register's field
  // does (fillVacatedGap): truth-warped preop labels then show the CSF or bone there, not brain.
  std::vector<std::uint8_t> vacated(cov.deformed.size(), 0);
  for (std::size_t v = 0; v < vacated.size(); ++v) vacated[v] = cov.reference[v] && !cov.deformed[v];
  fillVacatedGap(cov.field, vacated, exteriorSurface(truth.mesh));
  LabelImage labelsFine = resampleLabels(preop.labels, cov.field);
  PhantomOptions cleanOptions = po;
  cleanOptions.noiseSigma = 0;  // the intraop scan gets its own noise
  const PhantomCase clean = makePhantom(cleanOptions);
  ScalarImage t1Fine = resampleImage(clean.t1, cov.field, Interpolation::Linear, 0.0f);
  ic.timings.warp = secondsSince(t1);

  // Where tissue left: CSF, or air inside the craniotomy cylinder (no bone flap, no CSF).
  const auto t2 = Clock::now();
  double csfSum = 0;
  std::size_t csfCount = 0;
  for (std::size_t v = 0; v < clean.labels.data.size(); ++v)
    if (clean.labels.data[v] == kCsf) {
      csfSum += clean.t1.data[v];
      ++csfCount;
    }
  const float csfT1 = csfCount ? static_cast<float>(csfSum / csfCount) : 0.0f;
  const double r = o.craniotomy.radiusMm;
#pragma omp parallel for collapse(2) schedule(static)
  for (int k = 0; k < fine.size[2]; ++k)
    for (int j = 0; j < fine.size[1]; ++j)
      for (int i = 0; i < fine.size[0]; ++i) {
        const std::size_t v = fine.linear(i, j, k);
        if (cov.deformed[v]) continue;
        const Eigen::Vector3d d = fine.indexToPhysical(Eigen::Vector3d(i, j, k)) - truth.centre;
        const double axial = d.dot(truth.axis), rho = (d - axial * truth.axis).norm();
        if (rho < r && axial > -r && labelsFine.data[v] != 0) {
          labelsFine.data[v] = 0;
          t1Fine.data[v] = 0.0f;
        } else if (cov.reference[v]) {
          labelsFine.data[v] = kCsf;
          t1Fine.data[v] = csfT1;
        }
      }

  // Degrade: thick slices (mean of the sub-slices), noise; labels and field at slice centres.
  ic.t1.geometry = ic.labels.geometry = ic.field.geometry = grid;
  ic.t1.data.resize(grid.voxelCount());
  ic.labels.data.resize(grid.voxelCount());
  ic.field.data.resize(grid.voxelCount());
  std::mt19937_64 rng(o.seed * 0xD1B54A32D192ED03ull + 0x696e7472ull);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int k = 0; k < grid.size[2]; ++k)
    for (int j = 0; j < grid.size[1]; ++j)
      for (int i = 0; i < grid.size[0]; ++i) {
        const std::size_t v = grid.linear(i, j, k);
        const std::size_t c = centreVoxel(fine, ax, nsub, i, j, k);
        ic.labels.data[v] = labelsFine.data[c];
        ic.field.data[v] = cov.field.data[c];
        std::array<int, 3> f{i, j, k};
        f[ax] *= nsub;
        double sum = 0;
        for (int s = 0; s < nsub; ++s, ++f[ax]) sum += t1Fine.data[fine.linear(f[0], f[1], f[2])];
        const double n = im.noiseSigma > 0 ? im.noiseSigma * noise(rng) : 0.0;
        ic.t1.data[v] = static_cast<float>(sum / nsub + n);
      }

  ic.exposedCortex = exposedSurface(truth);
  ic.landmarks = pickLandmarks(truth, grid, o.landmarkCount, o.seed);
  ic.cogs = structureCogs(truth, preop.labels, ic.labels);
  ic.timings.images = secondsSince(t2);
  ic.timings.total = secondsSince(t0);
  return ic;
}

}  // namespace brainshift
