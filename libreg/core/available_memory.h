#pragma once
// How much memory this process may still allocate (for refusing work that would not fit).

namespace brainshift {

/// Bytes this process may still take: MemAvailable of /proc/meminfo, capped by the cgroup
/// (v2) limit less its current use (a container's limit can be far below the host's free
/// memory). NaN where neither is readable.
double availableMemoryBytes();

}  // namespace brainshift
