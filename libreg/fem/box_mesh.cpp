#include "fem/box_mesh.h"

#include <random>
#include <stdexcept>

#include "core/error.h"

namespace brainshift {

TetMesh boxMesh(const BoxMeshOptions& o) {
  if (o.nx < 1 || o.ny < 1 || o.nz < 1) throw InputError("boxMesh: nx, ny, nz must be >= 1");
  if (!(o.jitter >= 0 && o.jitter <= 0.2)) throw InputError("boxMesh: jitter must be in [0, 0.2]");
  const int px = o.nx + 1, py = o.ny + 1, pz = o.nz + 1;
  auto id = [&](int i, int j, int k) { return (k * py + j) * px + i; };
  TetMesh m;
  m.X.resize(3, px * py * pz);
  const Eigen::Vector3d h = o.size.cwiseQuotient(Eigen::Vector3d(o.nx, o.ny, o.nz));
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int k = 0; k < pz; ++k)
    for (int j = 0; j < py; ++j)
      for (int i = 0; i < px; ++i) {
        Eigen::Vector3d p = o.origin + Eigen::Vector3d(i, j, k).cwiseProduct(h);
        const bool onX = i == 0 || i == o.nx, onY = j == 0 || j == o.ny, onZ = k == 0 || k == o.nz;
        const Eigen::Vector3d r(U(rng), U(rng), U(rng));
        if (o.jitter > 0) {
          if (!onX) p.x() += o.jitter * h.x() * r.x();
          if (!onY) p.y() += o.jitter * h.y() * r.y();
          if (!onZ) p.z() += o.jitter * h.z() * r.z();
        }
        m.X.col(id(i, j, k)) = p;
      }
  // Kuhn split of the cube with corners v(b) = (i + b&1, j + (b>>1)&1, k + (b>>2)&1): the six
  // paths 0 → a → b → 7 along the axes.
  const int paths[6][2] = {{1, 3}, {1, 5}, {2, 3}, {2, 6}, {4, 5}, {4, 6}};
  m.tets.resize(4, 6 * o.nx * o.ny * o.nz);
  int t = 0;
  for (int k = 0; k < o.nz; ++k)
    for (int j = 0; j < o.ny; ++j)
      for (int i = 0; i < o.nx; ++i) {
        auto v = [&](int b) { return id(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1)); };
        for (const auto& p : paths) {
          m.tets.col(t) << v(0), v(p[0]), v(p[1]), v(7);
          if (tetVolume(m, t) < 0) std::swap(m.tets(2, t), m.tets(3, t));
          if (!(tetVolume(m, t) > 0)) throw std::logic_error("boxMesh: jitter produced a degenerate tet");
          ++t;
        }
      }
  m.labels = Eigen::VectorXi::Constant(m.tets.cols(), o.label);
  computeBoundaryFacets(m);
  return m;
}

}  // namespace brainshift
