#include "pipeline/solver_run.h"

#include "fem/dynamic_relaxation.h"

namespace brainshift {

const char* toString(SolverKind kind) {
  switch (kind) {
    case SolverKind::DynamicRelaxation: return "dynamic-relaxation";
    case SolverKind::Newton: return "newton";
    case SolverKind::Explicit: return "explicit";
  }
  return "?";
}

const char* elementName(TetFormulation f) {
  switch (f) {
    case TetFormulation::Linear: return "linear";
    case TetFormulation::NodalAveragedPressure: return "averaged-pressure";
    case TetFormulation::Quadratic: return "quadratic";
    case TetFormulation::QuadraticMeanDilatation: return "quadratic-mean-dilatation";
  }
  return "?";
}

SolveReport runSolver(const SolverChoice& c, const FeModel& model, const BoundaryConditions& bc,
                      const ContactConstraint& contact, Eigen::Matrix3Xd& u, std::vector<ExplicitSample>* history) {
  switch (c.kind) {
    case SolverKind::DynamicRelaxation: {
      DynamicRelaxationOptions o;
      if (c.toleranceMm) o.tolerance = *c.toleranceMm;
      if (c.maxIterations) o.maxIterations = *c.maxIterations;
      o.verbose = c.verbose;
      o.progress = c.progress;
      o.contact = contact;
      return solveDynamicRelaxation(model, bc, u, o);
    }
    case SolverKind::Newton: {
      NewtonOptions o;
      if (c.loadSteps) o.initialLoadSteps = *c.loadSteps;
      if (c.maxIterations) o.maxIterationsPerStep = *c.maxIterations;
      if (c.maxFactorBytes) o.maxFactorBytes = *c.maxFactorBytes;
      if (c.factorThreads) o.factorThreads = *c.factorThreads;
      if (c.linearSolver) o.linearSolver = *c.linearSolver;
      o.verbose = c.verbose;
      o.contact = contact;
      return solveNewton(model, bc, u, o);
    }
    case SolverKind::Explicit: {
      ExplicitDynamicsOptions o = c.explicitDynamics;
      if (c.maxIterations) o.maxSteps = *c.maxIterations;
      o.contact = contact;
      o.verbose = c.verbose;
      ExplicitDynamicsResult r = solveExplicitDynamics(model, bc, u, o);
      if (history) *history = std::move(r.history);
      return r.report;
    }
  }
  return {};
}

}  // namespace brainshift
