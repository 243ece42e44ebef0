#pragma once
// Outcome of a static solve. Numerical failures are statuses, never exceptions, and the
// returned displacement is always finite.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

namespace brainshift {

enum class SolveStatus {
  Converged,        ///< error estimate below the requested tolerance
  MaxIterations,    ///< iteration budget exhausted before convergence
  Diverged,         ///< the iteration blew up (e.g. time step above the stable one)
  InvertedElement,  ///< an element reached J ≤ 0
  OutOfMemory,      ///< Newton: the direct solver's factor would not fit (refused before factorising) or CHOLMOD ran out of memory
};
const char* toString(SolveStatus s);

/// Wall time of one phase of a solve.
struct PhaseTime {
  std::string name;     ///< e.g. "setup", "load", "relax", "assemble", "factorize"
  double seconds = 0;   ///< wall-clock seconds
};

struct SolveReport {
  SolveStatus status = SolveStatus::MaxIterations;  ///< outcome
  int iterations = 0;            ///< DR steps, or Newton iterations over all load steps
  double errorEstimate = 0;      ///< mm: DR bound ρ/(1−ρ)·max|Δu|; Newton: max |δu| of the last iteration
  double residual = 0;           ///< µN: largest out-of-balance nodal force component on free DOFs
  double minJ = 1;               ///< smallest element J at the returned state
  int invertedElement = -1;      ///< mesh id of the inverted element (InvertedElement), else −1
  Eigen::Vector3d invertedPosition = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
                                 ///< reference centroid of that element, mm (LPS)
  std::vector<PhaseTime> timings;  ///< wall time per phase
  std::string message;           ///< one-line human-readable summary

  bool converged() const { return status == SolveStatus::Converged; }
  double seconds() const;        ///< total wall time
};

}  // namespace brainshift
