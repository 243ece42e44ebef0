#include "core/thread_count.h"

#include "core/error.h"

namespace brainshift {

int checkedThreadCount(int requested, const std::string& name) {
  if (requested < 0 || requested > kMaxThreads)
    throw InputError(name + ": thread count " + std::to_string(requested) + " is outside 0.." +
                     std::to_string(kMaxThreads) + " (0: automatic)");
  return requested;
}

}  // namespace brainshift
