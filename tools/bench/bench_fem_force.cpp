// Benchmark of the FE core on structured box meshes (jittered Kuhn tets):
//  1. the hot loop: nanoseconds per tet per internal-force pass, by material, element
//     formulation and thread count;
//  2. a craniotomy-like solve (bottom fixed, a 60 mm disc of the top sinking 8 mm,
//     bi-modular ν = 0.49) with dynamic relaxation to 0.01 mm and, optionally, Newton.
// Prints tables and writes CSV. Options: --help.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "core/stopwatch.h"
#include "fem/box_mesh.h"
#include "fem/dynamic_relaxation.h"
#include "fem/fe_model.h"
#include "fem/newton_solver.h"
#include "parse_command_line.h"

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
  int cells = 22, passes = 60, newton = 0;
  std::string csv = "bench_fem_force.csv", solveCsv = "bench_fem_solve.csv";
  std::vector<double> solveSizes{4, 3};
  std::vector<std::string> only;  // materials to time (empty: all)
  CLI::App app{"bench_fem_force: the FE core's internal-force pass on a jittered box mesh by material, element and "
               "threads, then a craniotomy-like solve; prints tables and writes CSV"};
  app.add_option("--cells", cells, "box cells per side (4 mm each) of the force-pass mesh")->capture_default_str();
  app.add_option("--passes", passes, "timed force passes per configuration (a tenth for quadratic tets, at least 3)")
      ->capture_default_str();
  app.add_option("--csv", csv, "CSV file of the force passes")->capture_default_str();
  app.add_option("--solve-csv", solveCsv, "CSV file of the solves")->capture_default_str();
  CLI::Option* sizesOption = app.add_option("--solve-sizes", solveSizes, "mesh sizes of the solve, mm, comma "
                                                                         "separated (\"\": no solve)")
                                 ->delimiter(',')
                                 ->capture_default_str();
  app.add_option("--newton", newton, "0 or 1: Newton too, with its largest difference from DR")->capture_default_str();
  app.add_option("--materials", only, "materials to time, comma separated: neo-Hookean, bi-modular, Ogden, "
                                      "Ogden-2-term (default: all)")
      ->delimiter(',');
  if (const auto rc = bench::parseCommandLine(app, argc, argv)) return *rc;
  if (sizesOption->count() == 1 && sizesOption->results().front().empty()) solveSizes.clear();  // --solve-sizes ""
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
      {"Ogden", Ogden::fromYoungPoisson(1200, -4.7, 0.49)},
      {"Ogden-2-term", Ogden({{300, -4.7}, {100, 2.0}}, 1200 / (3 * 0.02))}};
  for (const auto& [name, mat] : materials) {
    if (!only.empty() && std::find(only.begin(), only.end(), name) == only.end()) continue;
    for (TetFormulation f : {TetFormulation::Linear, TetFormulation::NodalAveragedPressure, TetFormulation::Quadratic})
      for (int threads = 1; threads <= maxThreads; threads *= 2) {
        const FeModel model(mesh, {{1, mat, 1e-6}}, {f, threads});
        Eigen::Matrix3Xd u(3, model.nodeCount()), force(3, model.nodeCount());
        std::mt19937 rng(5);
        std::normal_distribution<double> N01;
        for (int i = 0; i < u.size(); ++i) u.data()[i] = 0.02 * N01(rng);
        ForceWorkspace ws = model.makeWorkspace();
        const int n = f == TetFormulation::Quadratic ? std::max(3, passes / 10) : passes;
        for (int w = 0; w < 3; ++w) model.internalForce(u, force, ws);
        const auto t0 = Clock::now();
        for (int p = 0; p < n; ++p) model.internalForce(u, force, ws);
        const double s = secondsSince(t0) / n;
        const double ns = s * 1e9 / mesh.tetCount();
        std::printf("%-12s %-20s %7d %12.1f %12.3f\n", name.c_str(), formulationName(f), threads, ns, s * 1e3);
        out << name << ',' << formulationName(f) << ',' << threads << ',' << mesh.tetCount() << ',' << ns << ','
            << s * 1e3 << '\n';
      }
  }
  std::printf("\nCSV written to %s\n", csv.c_str());

  // --- craniotomy-like solve on an 88 × 88 × 64 mm box --------------------------------
  std::printf("\ncraniotomy-like solve: 88x88x64 mm box, base fixed, 60 mm top disc sinks 8 mm, bi-modular nu=0.49\n");
  std::printf("%8s %8s %8s | %-16s %8s %10s %10s | %8s %10s\n", "size_mm", "tets", "nodes", "DR status", "steps",
              "DR_s", "err_mm", "Newton_it", "Newton_s");
  std::ofstream sout(solveCsv);
  sout << "size_mm,tets,nodes,dr_status,dr_steps,dr_seconds,dr_error_mm,newton_iterations,newton_seconds,max_diff_mm\n";
  for (double h : solveSizes) {
    BoxMeshOptions b;
    b.nx = b.ny = static_cast<int>(std::lround(88 / h));
    b.nz = static_cast<int>(std::lround(64 / h));
    b.size = Eigen::Vector3d(88, 88, 64);
    b.jitter = 0.15;
    const TetMesh box = boxMesh(b);
    const FeModel model(box, {{1, Bimodular::fromYoungPoisson(1800, 900, 0.49), 1.04e-6}});
    BoundaryConditions bc;
    for (int n = 0; n < box.nodeCount(); ++n) {
      const Eigen::Vector3d x = box.X.col(n);
      if (x.z() < 1e-9) bc.fixedNodes.push_back(n);
      if (x.z() > 64 - 1e-9 && std::hypot(x.x() - 44, x.y() - 44) <= 30)
        bc.prescribed.push_back({n, Eigen::Vector3d(0, 0, -8), {false, false, true}});
    }
    Eigen::Matrix3Xd uD, uN;
    const SolveReport rd = solveDynamicRelaxation(model, bc, uD);
    double tn = 0, diff = NAN;
    int itn = 0;
    if (newton) {
      const SolveReport rn = solveNewton(model, bc, uN);
      tn = rn.seconds();
      itn = rn.iterations;
      diff = (uD - uN).colwise().norm().maxCoeff();
    }
    std::printf("%8.1f %8d %8d | %-16s %8d %10.2f %10.4f | %8d %10.2f   (DR phases:", h, box.tetCount(),
                box.nodeCount(), toString(rd.status), rd.iterations, rd.seconds(), rd.errorEstimate, itn, tn);
    for (const auto& p : rd.timings) std::printf(" %s %.2f", p.name.c_str(), p.seconds);
    std::printf(")\n");
    sout << h << ',' << box.tetCount() << ',' << box.nodeCount() << ',' << toString(rd.status) << ',' << rd.iterations
         << ',' << rd.seconds() << ',' << rd.errorEstimate << ',' << itn << ',' << tn << ',' << diff << '\n';
  }
  std::printf("\nCSV written to %s\n", solveCsv.c_str());
  return 0;
}
