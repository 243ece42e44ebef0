// Solve benchmark (not a test): the default phantom's craniotomy scene (a 60 mm patch of
// cortex sinking 8 mm, base fixed) meshed at several sizes and solved by dynamic
// relaxation. Prints a table (ns per tet per internal-force pass, passes to converge, wall
// time) and writes CSV. Options: --help.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/stopwatch.h"
#include "fem/dynamic_relaxation.h"
#include "fem/fe_model.h"
#include "fem/newton_solver.h"
#include "mesh/image_mesher.h"
#include "parse_command_line.h"
#include "phantom.h"
#include "phantom_writer.h"
#include "pipeline/scene.h"
#include "pipeline/solve_job.h"

using namespace brainshift;

int main(int argc, char** argv) {
  std::string csv = "bench_solve.csv";
  std::vector<double> sizes{4, 3, 2};
  double tolerance = 0.01;
  int eigenIterations = DynamicRelaxationOptions{}.maxEigenIterations;
  bool verbose = false, elementMasses = false;
  int repeats = 1;
  std::vector<double> newtonSizes;  // sizes at which Newton also runs (the reference; slow)
  NewtonLinearSolver newtonLinear = NewtonLinearSolver::Auto;
  CLI::App app{"bench_solve: the default phantom's craniotomy scene meshed at several sizes and solved by dynamic "
               "relaxation (and Newton); prints a table and writes CSV"};
  app.add_option("--out", csv, "CSV file to write")->capture_default_str();
  app.add_option("--sizes", sizes, "mesh sizes, mm, comma separated")->delimiter(',')->capture_default_str();
  app.add_option("--tolerance", tolerance, "DR displacement error bound, mm")->capture_default_str();
  app.add_option("--eigen-iterations", eigenIterations, "power iterations for the DR step (0: from the rigorous "
                                                        "element bound only)")
      ->capture_default_str();
  app.add_flag("--verbose", verbose, "DR (and Newton) progress on stderr");
  app.add_flag("--element-masses", elementMasses, "DR masses from the element bounds only, without the "
                                                  "stiffness-scaled floor (the before/after study)");
  app.add_option("--repeats", repeats, "DR solves per size: solve_s is their median, with the min and max beside it, "
                                       "as a shared host's speed drifts by 25 % within minutes (below 1: 1)")
      ->capture_default_str();
  app.add_option("--newton", newtonSizes, "sizes, mm, at which Newton runs too (the reference; slow), with its "
                                          "difference from DR; comma separated")
      ->delimiter(',');
  app.add_option_function<std::string>(
         "--newton-linear",
         [&](const std::string& v) {
           if (!parseNewtonLinearSolver(v, newtonLinear))
             throw CLI::ValidationError("--newton-linear", "'" + v + "' is not auto, direct or iterative");
         },
         "Newton's linear solver: auto (iterative for the averaged-pressure tets benchmarked here), direct or "
         "iterative")
      ->default_str("auto");
  if (const auto rc = bench::parseCommandLine(app, argc, argv)) return *rc;
  repeats = std::max(1, repeats);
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
    const double tMesh = secondsSince(t);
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
    const double nsPerTet = secondsSince(t) / passes / model.elementCount() * 1e9;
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
      times.push_back(secondsSince(t));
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
      const double tNewton = secondsSince(t);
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
