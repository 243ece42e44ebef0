// Solve benchmark (not a test): the default phantom's craniotomy scene (a 60 mm patch of
// cortex sinking 8 mm, base fixed) meshed at several sizes and solved by dynamic
// relaxation. Prints a table (ns per tet per internal-force pass, passes to converge, wall
// time) and writes CSV. Usage: bench_solve [--out FILE.csv] [--sizes 4,3,2] [--tolerance MM]
// [--eigen-iterations N] (0: DR steps from the rigorous element bound only) [--verbose]
// (DR progress on stderr) [--newton 4,3] (Newton too at these sizes, with its difference from DR)
// [--newton-linear auto|direct|iterative] (Newton's linear solver; auto: iterative for
// the averaged-pressure tets benchmarked here) [--repeats N] (N DR solves per size: solve_s is their median, with the min and max beside it,
// as the shared host's speed drifts by ±25 % within minutes) [--element-masses] (DR masses
// from the element bounds only, without the stiffness-scaled floor: the before/after study)
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fem/dynamic_relaxation.h"
#include "fem/fe_model.h"
#include "fem/newton_solver.h"
#include "mesh/image_mesher.h"
#include "phantom.h"
#include "phantom_writer.h"
#include "pipeline/scene.h"
#include "pipeline/solve_job.h"

using namespace brainshift;
using Clock = std::chrono::steady_clock;

static double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

int main(int argc, char** argv) {
  std::string csv = "bench_solve.csv";
  std::vector<double> sizes{4, 3, 2};
  double tolerance = 0.01;
  int eigenIterations = DynamicRelaxationOptions{}.maxEigenIterations;
  bool verbose = false, elementMasses = false;
  int repeats = 1;
  std::vector<double> newtonSizes;  // sizes at which Newton also runs (the reference; slow)
  NewtonLinearSolver newtonLinear = NewtonLinearSolver::Auto;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) csv = argv[++i];
    else if (a == "--tolerance" && i + 1 < argc) tolerance = std::stod(argv[++i]);
    else if (a == "--eigen-iterations" && i + 1 < argc) eigenIterations = std::stoi(argv[++i]);
    else if (a == "--verbose") verbose = true;
    else if (a == "--element-masses") elementMasses = true;
    else if (a == "--repeats" && i + 1 < argc) repeats = std::max(1, std::stoi(argv[++i]));
    else if (a == "--newton" && i + 1 < argc) {
      std::stringstream ss(argv[++i]);
      for (std::string s; std::getline(ss, s, ',');) newtonSizes.push_back(std::stod(s));
    }
    else if (a == "--newton-linear" && i + 1 < argc) {
      const std::string v = argv[++i];
      if (!parseNewtonLinearSolver(v, newtonLinear)) {
        std::fprintf(stderr, "bench_solve: --newton-linear: '%s' is not auto, direct or iterative\n", v.c_str());
        return 2;
      }
    }
    else if (a == "--sizes" && i + 1 < argc) {
      sizes.clear();
      std::stringstream ss(argv[++i]);
      for (std::string s; std::getline(ss, s, ',');) sizes.push_back(std::stod(s));
    } else {
      std::fprintf(stderr, "usage: bench_solve [--out FILE.csv] [--sizes 4,3,2] [--tolerance MM] [--eigen-iterations N] [--verbose] [--newton 4,3] [--newton-linear auto|direct|iterative] [--repeats N] [--element-masses]\n");
      return 2;
    }
  }
  const auto dir = std::filesystem::temp_directory_path() / "brainshift_bench_solve";
  const PhantomOptions po;
  const PhantomCase ph = makePhantom(po);
  writePhantomCase(ph, po, dir);
  Scene scene = readScene(dir / "craniotomy_scene.json");
  std::printf("craniotomy scene of the default phantom; bi-modular, averaged-pressure tets, DR tolerance %g mm, %s masses\n\n",
              tolerance, elementMasses ? "element-bound" : "stiffness-scaled");
  std::printf("%7s %8s %8s %8s %11s %8s %9s %8s %9s %7s%s\n", "size_mm", "nodes", "tets", "mesh_s", "ns/tet/pass",
              "passes", "solve_s", "status", "max|u|mm", "min_J", repeats > 1 ? "  (solve_s: median; min, max)" : "");
  std::ofstream out(csv);
  out << "size_mm,nodes,tets,mesh_s,ns_per_tet_pass,passes,solve_s,status,error_estimate_mm,max_u_mm,min_J,"
         "newton_s,newton_iterations,newton_status,newton_peak_rss_mb,dr_vs_newton_max_mm,newton_linear,repeats,solve_min_s,solve_max_s,"
         "masses\n";
  for (double s : sizes) {
    scene.mesh.meshing.sizeMm = s;
    auto t = Clock::now();
    const TetMesh mesh = meshLabelImage(ph.labels, scene.mesh.meshing);
    const double tMesh = since(t);
    const SceneLoads loads = resolveScene(scene, mesh);
    FeModelOptions mo;
    mo.formulation = sceneFormulation(scene);
    const FeModel model(mesh, sceneRegions(scene), mo);
    // Internal-force pass cost at a small non-trivial state.
    Eigen::Matrix3Xd u = Eigen::Matrix3Xd::Random(3, model.nodeCount()) * 0.01, f(3, model.nodeCount());
    ForceWorkspace ws = model.makeWorkspace();
    model.internalForce(u, f, ws);
    const int passes = 200;
    t = Clock::now();
    for (int k = 0; k < passes; ++k) model.internalForce(u, f, ws);
    const double nsPerTet = since(t) / passes / model.elementCount() * 1e9;
    DynamicRelaxationOptions o;
    o.tolerance = tolerance;
    o.maxEigenIterations = eigenIterations;
    o.verbose = verbose;
    o.stiffnessMasses = !elementMasses;
    SolveReport r;
    std::vector<double> times;
    for (int k = 0; k < repeats; ++k) {  // the same deterministic solve each time
      t = Clock::now();
      r = solveDynamicRelaxation(model, sceneBoundaryConditions(loads, model, mesh), u, o);
      times.push_back(since(t));
    }
    std::sort(times.begin(), times.end());
    const std::size_t mid = times.size() / 2;
    const double tSolve = times.size() % 2 ? times[mid] : 0.5 * (times[mid - 1] + times[mid]);  // median
    const double maxU = u.colwise().norm().maxCoeff();
    std::printf("%7.1f %8d %8d %8.2f %11.1f %8d %9.2f %8s %9.3f %7.3f", s, mesh.nodeCount(), mesh.tetCount(), tMesh,
                nsPerTet, r.iterations, tSolve, toString(r.status), maxU, r.minJ);
    if (repeats > 1) std::printf("  (%.2f, %.2f over %d)", times.front(), times.back(), repeats);
    std::printf("\n");
    std::fprintf(stderr, "  %s\n  phases:", r.message.c_str());
    for (const auto& phase : r.timings) std::fprintf(stderr, " %s %.3f s", phase.name.c_str(), phase.seconds);
    std::fprintf(stderr, "\n");
    std::fflush(stdout);
    out << s << ',' << mesh.nodeCount() << ',' << mesh.tetCount() << ',' << tMesh << ',' << nsPerTet << ','
        << r.iterations << ',' << tSolve << ',' << toString(r.status) << ',' << r.errorEstimate << ',' << maxU << ','
        << r.minJ;
    if (std::find(newtonSizes.begin(), newtonSizes.end(), s) != newtonSizes.end()) {
      Eigen::Matrix3Xd un;
      NewtonOptions no;
      no.verbose = verbose;
      no.linearSolver = newtonLinear;
      t = Clock::now();
      const SolveReport rn = solveNewton(model, sceneBoundaryConditions(loads, model, mesh), un, no);
      const double tNewton = since(t);
      rusage ru{};
      getrusage(RUSAGE_SELF, &ru);  // peak of the process so far: Newton's factor dominates it (when it ran)
      // Only a converged Newton solution is a reference (an OutOfMemory one is u = 0).
      const double diff = rn.converged() ? (u - un).colwise().norm().maxCoeff() : NAN;
      std::printf("%7s Newton: %s after %d iterations, %.1f s, peak RSS %.0f MB", "", toString(rn.status), rn.iterations,
                  tNewton, ru.ru_maxrss / 1024.0);
      if (rn.converged()) std::printf("; max |u_DR - u_Newton| %.4f mm", diff);
      std::printf("\n");
      std::printf("%7s %s\n", "", rn.message.c_str());
      std::fprintf(stderr, "  Newton phases:");
      for (const auto& phase : rn.timings) std::fprintf(stderr, " %s %.3f s", phase.name.c_str(), phase.seconds);
      std::fprintf(stderr, "\n");
      std::fflush(stdout);
      out << ',' << tNewton << ',' << rn.iterations << ',' << toString(rn.status) << ',' << ru.ru_maxrss / 1024.0 << ',';
      if (rn.converged()) out << diff;
      out << ',' << (rn.message.find("conjugate gradients") != std::string::npos ? "iterative" : "direct");
    } else {
      out << ",,,,,,";
    }
    out << ',' << repeats << ',' << times.front() << ',' << times.back() << ',' << (elementMasses ? "element-bound" : "stiffness-scaled") << '\n';
  }
  std::printf("\nwrote %s\n", csv.c_str());
  return 0;
}
