// checkedThreadCount: 0..kMaxThreads pass unchanged; anything else is an InputError naming
// the option.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>

#include "core/error.h"
#include "core/thread_count.h"

using namespace brainshift;

TEST(ThreadCount, PassesCountsUpToTheMaximum) {
  for (int n : {0, 1, 2, 3, 64, kMaxThreads}) EXPECT_EQ(checkedThreadCount(n, "threads"), n);
}

TEST(ThreadCount, UsableCountsAreClampedToTheHardware) {
  const int hardware = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  EXPECT_EQ(usableThreadCount(0, "threads"), 0);  // automatic stays automatic
  EXPECT_EQ(usableThreadCount(1, "threads"), 1);
  EXPECT_EQ(usableThreadCount(kMaxThreads, "threads"), std::min(hardware, kMaxThreads));
  EXPECT_THROW(usableThreadCount(kMaxThreads + 1, "threads"), InputError);
}

TEST(ThreadCount, RefusesNegativeAndHugeCountsNamingTheOption) {
  for (int n : {-1, kMaxThreads + 1, 100000}) {
    try {
      checkedThreadCount(n, "scene.json: solver.threads");
      ADD_FAILURE() << n << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("scene.json: solver.threads: thread count " + std::to_string(n)),
                std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::to_string(kMaxThreads)), std::string::npos) << e.what();
    }
  }
}
