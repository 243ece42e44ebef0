#pragma once
// The bound on user-chosen thread counts. A count far above any machine's cores only
// oversubscribes them, and a huge one exhausts the process's thread or stack limits inside
// the OpenMP runtime (a crash, not an error): such counts are refused up front.
#include <string>

namespace brainshift {

/// Largest thread count accepted wherever a thread count is chosen (OpenMP element loops,
/// sampling, factorisation), 0 meaning automatic.
constexpr int kMaxThreads = 256;

/// Returns `requested` if 0 ≤ requested ≤ kMaxThreads; otherwise throws InputError naming
/// `name` (the option or key, e.g. "scene.json: solver.threads").
int checkedThreadCount(int requested, const std::string& name);

/// The threads a request gets: checkedThreadCount(requested, name), at most the machine's
/// hardware threads (more only oversubscribe the cores); 0 stays 0 (automatic).
int usableThreadCount(int requested, const std::string& name);

}  // namespace brainshift
