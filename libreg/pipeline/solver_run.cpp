#include "pipeline/solver_run.h"

#include <sstream>

#include "core/error.h"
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

namespace {

// Throws InputError naming c.toleranceName when the tolerance is below the floor of the model.
void refuseUnreachableTolerance(const SolverChoice& c, const FeModel& model) {
  if (!c.toleranceMm) return;
  const Eigen::Matrix3Xd& X = model.referencePositions();
  const double extent = (X.rowwise().maxCoeff() - X.rowwise().minCoeff()).norm();
  const double floor = kMinRelativeTolerance * extent;
  if (*c.toleranceMm >= floor) return;
  std::ostringstream m;
  m.precision(3);
  m << c.toleranceName << ": " << *c.toleranceMm << " mm is below the smallest reachable tolerance, "
    << kMinRelativeTolerance << " × the model's extent of " << extent << " mm = " << floor << " mm";
  throw InputError(m.str());
}

}  // namespace

SolveReport runSolver(const SolverChoice& c, const FeModel& model, const BoundaryConditions& bc,
                      const ContactConstraint& contact, Eigen::Matrix3Xd& u, std::vector<ExplicitSample>* history) {
  switch (c.kind) {
    case SolverKind::DynamicRelaxation: {
      refuseUnreachableTolerance(c, model);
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
