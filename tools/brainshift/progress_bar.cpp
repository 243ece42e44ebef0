#include "progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace brainshift::cli {

ProgressBar::ProgressBar() : tty_(::isatty(2) != 0) {}

void ProgressBar::update(const std::string& stage, double fraction) {
  const auto now = Clock::now();
  if (stage != stage_) {
    stage_ = stage;
    start_ = now;
    lastPercent_ = -1;
  }
  const int percent = static_cast<int>(100 * std::clamp(fraction, 0.0, 1.0));
  if (percent == lastPercent_) return;
  lastPercent_ = percent;
  const double s = std::chrono::duration<double>(now - start_).count();
  if (!tty_) {
    if (percent == 100) std::fprintf(stderr, "[register] %-7s done %7.2f s\n", stage.c_str(), s);
    return;
  }
  constexpr int kWidth = 24;
  const int filled = percent * kWidth / 100;
  std::fprintf(stderr, "\r[register] %-7s [%s%s] %3d %% %6.1f s", stage.c_str(), std::string(filled, '#').c_str(),
               std::string(kWidth - filled, ' ').c_str(), percent, s);
  if (percent == 100) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace brainshift::cli
