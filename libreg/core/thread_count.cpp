#include "core/thread_count.h"

#include <algorithm>
#include <thread>

#include "core/error.h"

namespace brainshift {

int checkedThreadCount(int requested, const std::string& name) {
  if (requested < 0 || requested > kMaxThreads)
    throw InputError(name + ": thread count " + std::to_string(requested) + " is outside 0.." +
                     std::to_string(kMaxThreads) + " (0: automatic)");
  return requested;
}

int usableThreadCount(int requested, const std::string& name) {
  const int hardware = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int n = checkedThreadCount(requested, name);
  return n == 0 ? 0 : std::min(n, hardware);
}

}  // namespace brainshift
