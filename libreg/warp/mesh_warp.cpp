#include "warp/mesh_warp.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/stopwatch.h"
#include "warp/huge_pages.h"

namespace brainshift {
namespace {

// One deformed tet in the grid's continuous-index space v = (i, j, k):
//   λ(v) = L · [v; 1]   (barycentric coordinates λ0..λ3 in the deformed tet)
//   d(v) = G · [v; 1]   with G = −U·L, U = [u0 u1 u2 u3], since
//   φ⁻¹(x) − x = Σ λa Xa − Σ λa xa = −Σ λa ua.
struct TetRaster {
  Eigen::Matrix4d L;
  Eigen::Matrix<double, 3, 4> G;
  Eigen::Vector4d negInvBeta;  // −1/L(a,0) (0 where L(a,0) = 0): row bounds without divisions
  std::array<int, 3> lo, hi;  // voxel bounding box (inclusive), clipped to the grid
};

double det3(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return a.dot(b.cross(c));
}

}  // namespace

DisplacementImage meshResamplingField(const TetMesh& mesh, const Eigen::Matrix3Xd& u, const ImageGeometry& grid,
                                      const MeshWarpOptions& options, MeshWarpReport* report,
                                      std::vector<std::uint8_t>* coveredOut) {
  const auto t0 = Clock::now();
  if (u.cols() != mesh.X.cols())
    throw InputError("meshResamplingField: displacement has " + std::to_string(u.cols()) +
                     " nodes, mesh has " + std::to_string(mesh.X.cols()));
  DisplacementImage field;
  field.geometry = grid;
  const std::size_t nVox = grid.voxelCount();
  detail::assignHuge(field.data, nVox, Eigen::Vector3f(Eigen::Vector3f::Zero()));  // OutsideMesh::Zero
  const int M = mesh.tetCount();

  // Physical → continuous index: v = A⁻¹ (x − origin), A = direction · diag(spacing).
  const Eigen::Matrix3d A = grid.direction * grid.spacing.asDiagonal();
  if (!(grid.spacing.minCoeff() > 0) || !(std::abs(A.determinant()) > 1e-12 * grid.spacing.prod()))
    throw InputError("meshResamplingField: grid spacing must be positive and its direction matrix invertible");
  const Eigen::Matrix3d Ainv = A.inverse();

  std::vector<TetRaster> rasters;
  detail::assignHuge(rasters, static_cast<std::size_t>(M), TetRaster{});
  std::vector<std::uint8_t> valid(static_cast<std::size_t>(M), 0);
  int inverted = 0;
  const double tol = options.barycentricTolerance;
#pragma omp parallel for schedule(static) reduction(+ : inverted)
  for (int t = 0; t < M; ++t) {
    Eigen::Matrix<double, 3, 4> q, U;
    Eigen::Vector3d Xr[4], xd[4];
    for (int a = 0; a < 4; ++a) {
      const int n = mesh.tets(a, t);
      Xr[a] = mesh.X.col(n);
      U.col(a) = u.col(n);
      xd[a] = Xr[a] + U.col(a);
      q.col(a) = Ainv * (xd[a] - grid.origin);
    }
    const double V0 = det3(Xr[1] - Xr[0], Xr[2] - Xr[0], Xr[3] - Xr[0]);
    const double V = det3(xd[1] - xd[0], xd[2] - xd[0], xd[3] - xd[0]);
    // J = V/V0; a non-positive J (or a degenerate reference tet, or NaN) has no inverse map.
    if (!(V0 > 0) || !(V > 0)) {
      ++inverted;
      continue;
    }
    Eigen::Matrix3d D;
    D << q.col(1) - q.col(0), q.col(2) - q.col(0), q.col(3) - q.col(0);
    const Eigen::Matrix3d B = D.inverse();  // λ1..3 = B (v − q0)
    TetRaster& r = rasters[static_cast<std::size_t>(t)];
    r.L.block<3, 3>(1, 0) = B;
    r.L.block<3, 1>(1, 3) = -B * q.col(0);
    r.L.row(0) = -r.L.block<3, 4>(1, 0).colwise().sum();
    r.L(0, 3) += 1.0;
    r.G = -U * r.L;
    for (int a = 0; a < 4; ++a) r.negInvBeta[a] = r.L(a, 0) != 0 ? -1.0 / r.L(a, 0) : 0.0;
    const Eigen::Vector3d qmin = q.rowwise().minCoeff(), qmax = q.rowwise().maxCoeff();
    bool empty = false;
    for (int a = 0; a < 3; ++a) {
      // Clipped as doubles first: a tet far outside the grid must not overflow the int cast.
      r.lo[a] = static_cast<int>(std::max(0.0, std::ceil(qmin[a] - 1e-6)));
      r.hi[a] = static_cast<int>(std::min(grid.size[a] - 1.0, std::floor(qmax[a] + 1e-6)));
      if (r.lo[a] > r.hi[a]) empty = true;
    }
    valid[static_cast<std::size_t>(t)] = empty ? 0 : 1;
  }

  // Tets per k-plane (CSR, increasing tet id). Each plane is filled by one thread visiting
  // its tets in id order, so a voxel on a shared face goes to the lowest tet id containing
  // it: race-free and independent of the thread count.
  const int nk = grid.size[2];
  std::vector<std::size_t> start(static_cast<std::size_t>(nk) + 1, 0);
  for (int t = 0; t < M; ++t)
    if (valid[static_cast<std::size_t>(t)])
      for (int k = rasters[t].lo[2]; k <= rasters[t].hi[2]; ++k) ++start[static_cast<std::size_t>(k) + 1];
  for (int k = 0; k < nk; ++k) start[k + 1] += start[k];
  std::vector<int> planeTets(start[static_cast<std::size_t>(nk)]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (int t = 0; t < M; ++t)
      if (valid[static_cast<std::size_t>(t)])
        for (int k = rasters[t].lo[2]; k <= rasters[t].hi[2]; ++k) planeTets[fill[k]++] = t;
  }

  std::vector<std::uint8_t> covered;
  detail::assignHuge(covered, nVox, std::uint8_t{0});
  std::size_t inside = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : inside)
  for (int k = 0; k < nk; ++k) {
    for (std::size_t e = start[k]; e < start[k + 1]; ++e) {
      const TetRaster& r = rasters[static_cast<std::size_t>(planeTets[e])];
      // Each λa is affine in i along a row: λa + tol = α + β i, α stepping by L(a,1) per row;
      // keep the i with every λa ≥ −tol, i.e. i ≥ −α/β for β > 0 and i ≤ −α/β for β < 0.
      Eigen::Vector4d alpha = r.L.col(2) * k + r.L.col(3) + r.L.col(1) * r.lo[1];
      alpha.array() += tol;
      Eigen::Vector3d d0 = r.G.col(2) * k + r.G.col(3) + r.G.col(1) * r.lo[1];
      for (int j = r.lo[1]; j <= r.hi[1]; ++j, alpha += r.L.col(1), d0 += r.G.col(1)) {
        double ilo = r.lo[0], ihi = r.hi[0];
        for (int a = 0; a < 4; ++a) {
          const double bound = alpha[a] * r.negInvBeta[a];
          if (r.L(a, 0) > 0) ilo = std::max(ilo, std::ceil(bound));
          else if (r.L(a, 0) < 0) ihi = std::min(ihi, std::floor(bound));
          else if (alpha[a] < 0) ihi = ilo - 1;
        }
        if (ilo > ihi) continue;
        const std::size_t row = grid.linear(0, j, k);
        for (int i = static_cast<int>(ilo); i <= static_cast<int>(ihi); ++i) {
          const std::size_t v = row + static_cast<std::size_t>(i);
          if (covered[v]) continue;
          covered[v] = 1;
          ++inside;
          field.data[v] = (d0 + r.G.col(0) * i).cast<float>();
        }
      }
    }
  }

  if (report) {
    report->insideVoxels = inside;
    report->outsideVoxels = nVox - inside;
    report->invertedTets = inverted;
    report->seconds = secondsSince(t0);
  }
  if (coveredOut) *coveredOut = std::move(covered);
  return field;
}

DisplacementImage meshModelingField(const TetMesh& mesh, const Eigen::Matrix3Xd& u, const ImageGeometry& grid,
                                    MeshWarpReport* report) {
  if (u.cols() != mesh.X.cols())
    throw InputError("meshModelingField: displacement has " + std::to_string(u.cols()) + " nodes, mesh has " +
                     std::to_string(mesh.X.cols()));
  TetMesh deformed = mesh;
  deformed.X += u;
  return meshResamplingField(deformed, -u, grid, {}, report);
}

}  // namespace brainshift
