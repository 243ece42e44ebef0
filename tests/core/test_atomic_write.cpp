#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/atomic_write.h"
#include "core/error.h"

using namespace brainshift;
namespace fs = std::filesystem;

TEST(AtomicWrite, FailedWriteLeavesNothingBehind) {
  const fs::path dir = fs::temp_directory_path() / "brainshift_atomic_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path target = dir / "out.txt";
  EXPECT_THROW(writeAtomically(target, [&](const fs::path& tmp) {
                 std::ofstream(tmp) << "half";
                 throw OutputError("disk full");
               }),
               OutputError);
  EXPECT_TRUE(fs::is_empty(dir)) << "temporary or target left behind";
  writeAtomically(target, [&](const fs::path& tmp) {
    // A private directory beside the target, holding the target's own file name.
    EXPECT_EQ(tmp.parent_path().parent_path(), target.parent_path());
    EXPECT_EQ(tmp.filename(), target.filename());
    std::ofstream(tmp) << "whole";
  });
  std::ifstream in(target);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "whole");
  EXPECT_THROW(writeAtomically(dir / "missing" / "x.txt", [](const fs::path&) {}), OutputError);
  fs::remove_all(dir);
}
