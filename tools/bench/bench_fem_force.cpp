// Benchmark of the FE hot loop: nanoseconds per tet per internal-force pass, by material,
// element formulation and thread count, on structured box meshes (jittered Kuhn tets).
// Prints a table and writes CSV. Usage:
//   bench_fem_force [--cells 22] [--passes 60] [--csv bench_fem_force.csv]
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "fem/box_mesh.h"
#include "fem/fe_model.h"

using namespace brainshift;

namespace {
const char* formulationName(TetFormulation f) {
  switch (f) {
    case TetFormulation::Linear: return "linear";
    case TetFormulation::NodalAveragedPressure: return "nodal-avg-pressure";
    case TetFormulation::Quadratic: return "quadratic";
    case TetFormulation::QuadraticMeanDilatation: return "quadratic-mean-dil";
  }
  return "?";
}
}  // namespace

int main(int argc, char** argv) {
  int cells = 22, passes = 60;
  std::string csv = "bench_fem_force.csv";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--cells")) cells = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--passes")) passes = std::stoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--csv")) csv = argv[i + 1];
    else { std::fprintf(stderr, "unknown option %s\n", argv[i]); return 2; }
  }
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = cells;
  o.size = Eigen::Vector3d::Constant(4.0 * cells);  // 4 mm cells
  o.jitter = 0.15;
  const TetMesh mesh = boxMesh(o);
  const int maxThreads = omp_get_max_threads();
  std::printf("internal-force pass: %d tets, %d nodes, up to %d threads\n\n", mesh.tetCount(), mesh.nodeCount(),
              maxThreads);
  std::printf("%-12s %-20s %7s %12s %12s\n", "material", "formulation", "threads", "ns/tet", "ms/pass");
  std::ofstream out(csv);
  out << "material,formulation,threads,tets,ns_per_tet,ms_per_pass\n";
  const std::vector<std::pair<std::string, Material>> materials{
      {"neo-Hookean", NeoHookean::fromYoungPoisson(3000, 0.49)},
      {"bi-modular", Bimodular::fromYoungPoisson(1800, 900, 0.49)},
      {"Ogden", Ogden::fromYoungPoisson(1200, -4.7, 0.49)}};
  for (const auto& [name, mat] : materials)
    for (TetFormulation f : {TetFormulation::Linear, TetFormulation::NodalAveragedPressure, TetFormulation::Quadratic})
      for (int threads = 1; threads <= maxThreads; threads *= 2) {
        const FeModel model(mesh, {{1, mat, 1e-6}}, {f, threads});
        Eigen::Matrix3Xd u(3, model.nodeCount()), force(3, model.nodeCount());
        std::mt19937 rng(5);
        std::normal_distribution<double> N01;
        for (int i = 0; i < u.size(); ++i) u.data()[i] = 0.02 * N01(rng);
        ForceWorkspace ws = model.makeWorkspace();
        const bool slow = f == TetFormulation::Quadratic || name == "Ogden";
        const int n = slow ? std::max(3, passes / 10) : passes;
        for (int w = 0; w < 3; ++w) model.internalForce(u, force, ws);
        const auto t0 = std::chrono::steady_clock::now();
        for (int p = 0; p < n; ++p) model.internalForce(u, force, ws);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
        const double ns = s * 1e9 / mesh.tetCount();
        std::printf("%-12s %-20s %7d %12.1f %12.3f\n", name.c_str(), formulationName(f), threads, ns, s * 1e3);
        out << name << ',' << formulationName(f) << ',' << threads << ',' << mesh.tetCount() << ',' << ns << ','
            << s * 1e3 << '\n';
      }
  std::printf("\nCSV written to %s\n", csv.c_str());
  return 0;
}
