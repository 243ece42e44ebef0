// `brainshift solve`: run a scene file (docs/scene.md) and write result.vtu + solve.json.
#include <iostream>

#include "commands.h"
#include "fem/solve_report.h"
#include "pipeline/scene.h"
#include "pipeline/solve_job.h"
#include "pipeline/solver_run.h"

namespace brainshift::cli {

void addSolveCommand(CLI::App& app) {
  struct Args {
    std::string scene, out;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("solve", "Finite-deformation static solve of a scene (docs/scene.md)");
  c->add_option("--scene", a->scene, "scene file (JSON)")->required()->check(CLI::ExistingFile);
  c->add_option("--out", a->out, "output directory (result.vtu, solve.json)")->required();
  c->add_flag("--quiet", a->quiet, "no progress on stderr");
  c->callback([a] {
    const Scene scene = readScene(a->scene);
    if (!a->quiet) std::cerr << "solving " << a->scene << " (" << toString(scene.solver.type) << ", " << elementName(scene.solver.element)
                            << ")\n";
    const SolveJobReport r = runSolveJob(scene, a->out, !a->quiet);
    for (const auto& line : r.conditions) std::cout << "  " << line << "\n";
    std::cout << "mesh: " << r.nodes << " nodes, " << r.tets << " tets\n"
              << "status: " << toString(r.solve.status) << " after " << r.solve.iterations
              << " iterations; error estimate " << r.solve.errorEstimate << " mm; min J " << r.solve.minJ
              << "; max |u| " << r.maxDisplacementMm << " mm\n";
    for (const auto& s : r.stages) std::cout << "  " << s.name << ": " << s.seconds << " s\n";
    for (const auto& f : r.written) std::cout << "wrote " << f << "\n";
    if (!r.solve.converged()) throw NumericalFailure("solve did not converge: " + r.solve.message);
  });
}

}  // namespace brainshift::cli
