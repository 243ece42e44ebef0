#pragma once
// A one-line progress bar on stderr for the stages of `brainshift register`.
#include <string>

#include "core/stopwatch.h"

namespace brainshift::cli {

/// Draws `[register] solve    [########            ]  40 %   3.1 s` and redraws it in place
/// on a terminal; elsewhere (logs, Slicer) it prints one line per finished stage only.
class ProgressBar {
 public:
  ProgressBar();
  /// Stage `stage` is at `fraction` (0 at its start, 1 at its end).
  void update(const std::string& stage, double fraction);

 private:
  bool tty_;
  std::string stage_;
  int lastPercent_ = -1;
  Clock::time_point start_;
};

}  // namespace brainshift::cli
