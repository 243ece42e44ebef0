#pragma once
// Wall-clock timing of stages and solver phases (seconds, monotonic clock).
#include <chrono>

namespace brainshift {

using Clock = std::chrono::steady_clock;

/// Seconds elapsed since t0 on Clock.
inline double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace brainshift
