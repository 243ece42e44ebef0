#include "core/available_memory.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <string>

namespace brainshift {

double availableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key, unit;
  double kb = 0;
  double available = std::numeric_limits<double>::quiet_NaN();
  while (in >> key >> kb >> unit)
    if (key == "MemAvailable:") {
      available = kb * 1024.0;
      break;
    }
  std::ifstream maxIn("/sys/fs/cgroup/memory.max"), curIn("/sys/fs/cgroup/memory.current");
  double limit = 0, current = 0;
  if (maxIn >> limit && curIn >> current && limit > current)  // "max" (no limit) fails to parse
    available = std::isnan(available) ? limit - current : std::min(available, limit - current);
  return available;
}

}  // namespace brainshift
