#pragma once
// The texts of a registration's outputs that say what was run: solve.json and the report's
// "modelled" line.
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "fem/solve_report.h"
#include "mesh/image_mesher.h"
#include "pipeline/intraop_evidence.h"
#include "pipeline/register_job.h"
#include "pipeline/solver_run.h"

namespace brainshift {

/// %g formatting.
std::string num(double v);

/// Material with its moduli, for the report.
std::string describe(const Material& m);

/// solve.json: status, solver, element, iterations, error estimate, residual, min J, sizes,
/// evidence, boundary conditions and solver phase times (plus the inverted element, if any).
nlohmann::json solveJson(const SolveReport& s, const EvidenceLoads& loads, const std::vector<std::string>& conditions,
                         int nodes, int tets, const RegistrationOptions& o);

/// What the fixed end is: "brainstem (label 16)", "brainstem (label 4), spine (label 9)", or
/// "the mesh (no fixed-end label)".
std::string fixedEndName(const LabelPlan& plan);

/// The report's "modelled" line: tets, sizes and refinements, labels with their names, roles
/// and materials, voids, contact, fixed end, solver with its iterations.
std::string modelledSummary(const RegistrationOptions& opt, const LabelPlan& plan, const std::set<Label>& voids,
                            int tets, const std::vector<RefinementBall>& refine, const std::set<int>& meshLabels,
                            int iterations);

}  // namespace brainshift
