#include "fem/solve_report.h"

namespace brainshift {

const char* toString(SolveStatus s) {
  switch (s) {
    case SolveStatus::Converged: return "Converged";
    case SolveStatus::MaxIterations: return "MaxIterations";
    case SolveStatus::Diverged: return "Diverged";
    case SolveStatus::InvertedElement: return "InvertedElement";
    case SolveStatus::OutOfMemory: return "OutOfMemory";
  }
  return "?";
}

double SolveReport::seconds() const {
  double s = 0;
  for (const auto& p : timings) s += p.seconds;
  return s;
}

}  // namespace brainshift
