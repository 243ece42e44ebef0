#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "pipeline/output_staging.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("brainshift_staging_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
void put(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
std::string get(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
// Entries of `dir` whose name starts with `prefix`.
int countPrefixed(const fs::path& dir, const std::string& prefix) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind(prefix, 0) == 0;
  return n;
}
}  // namespace

// The job's own files are replaced as a set (an old one it does not write is gone); files of
// other programs, and directories of them, stay; nothing of the staging is left.
TEST(OutputStaging, CommitReplacesTheOwnedSetAndKeepsOtherFiles) {
  const fs::path root = scratch("replace"), out = root / "out";
  fs::create_directories(out / "notes");
  put(out / "a.txt", "old a");
  put(out / "b.txt", "old b");
  put(out / "user.txt", "the user's");
  put(out / "notes" / "n.txt", "the user's note");
  {
    OutputStaging s(out, {"a.txt", "b.txt"});
    put(s.file("a.txt"), "new a");
    EXPECT_EQ(get(out / "a.txt"), "old a");  // nothing moves before the commit
    const std::vector<fs::path> written = s.commit();
    ASSERT_EQ(written.size(), 1u);
    EXPECT_EQ(written[0], out / "a.txt");
  }
  EXPECT_EQ(get(out / "a.txt"), "new a");
  EXPECT_FALSE(fs::exists(out / "b.txt"));
  EXPECT_EQ(get(out / "user.txt"), "the user's");
  EXPECT_EQ(get(out / "notes" / "n.txt"), "the user's note");
  EXPECT_EQ(countPrefixed(root, ".out.staging-"), 0);
}

// --out given as a symbolic link to a directory: the directory it points to gets the new set,
// and the link stays a link.
TEST(OutputStaging, SymbolicLinkToTheOutputDirectoryStaysALink) {
  const fs::path root = scratch("symlink"), real = root / "real", link = root / "link";
  fs::create_directories(real);
  put(real / "a.txt", "old");
  fs::create_directory_symlink(real, link);
  {
    OutputStaging s(link, {"a.txt"});
    put(s.file("a.txt"), "new");
    s.commit();
  }
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(get(real / "a.txt"), "new");
  EXPECT_EQ(get(link / "a.txt"), "new");
}

// Without a commit (a failed job) the earlier set is untouched and no output directory is
// created where there was none.
TEST(OutputStaging, NoCommitLeavesTheEarlierSet) {
  const fs::path root = scratch("nocommit");
  {
    OutputStaging s(root / "fresh", {"a.txt"});
    put(s.file("a.txt"), "new");
  }
  EXPECT_FALSE(fs::exists(root / "fresh"));
  fs::create_directories(root / "out");
  put(root / "out" / "a.txt", "old");
  {
    OutputStaging s(root / "out", {"a.txt"});
    put(s.file("a.txt"), "new");
  }
  EXPECT_EQ(get(root / "out" / "a.txt"), "old");
  EXPECT_EQ(countPrefixed(root, ".out.staging-"), 0);
}

// A second run into the same directory is refused (InputError naming it) while the first
// holds it, and accepted after.
TEST(OutputStaging, SecondRunIntoTheSameDirectoryIsRefused) {
  const fs::path root = scratch("lock"), out = root / "out";
  {
    OutputStaging first(out, {});
    try {
      OutputStaging second(out / "", {});  // the same directory, spelt differently
      FAIL() << "second run accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(out.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("another brainshift run"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(OutputStaging(out, {}));
}

// Fault injection: runs killed at random points, the commit included, leave either the
// complete old set or the complete new one, never a mix; the next run removes what killed
// runs left.
TEST(OutputStaging, KilledRunsLeaveOneCompleteSet) {
  const fs::path root = scratch("kill"), out = root / "out";
  constexpr int kFiles = 20;
  std::vector<std::string> owned;
  for (int f = 0; f < kFiles; ++f) owned.push_back("f" + std::to_string(f) + ".txt");
  auto run = [&](int generation) {  // one job: writes every file with its generation, commits
    OutputStaging s(out, owned);
    for (const auto& n : owned) put(s.file(n), std::to_string(generation));
    s.commit();
  };
  auto child = [&](int generation) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      try {
        run(generation);
      } catch (...) {
        ::_exit(1);
      }
      ::_exit(0);
    }
    return pid;
  };
  // How long one job takes here: the kills fall anywhere within it.
  run(0);
  auto t0 = std::chrono::steady_clock::now();
  pid_t pid = child(1);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const double jobUs = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> when(0.0, 1.2 * jobUs);
  std::set<std::string> seen = {"0", "1"};
  int completedByKillTime = 0;
  for (int generation = 2; generation < 102; ++generation) {
    pid = child(generation);
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(when(rng))));
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    completedByKillTime += WIFEXITED(status);
    // One set, whole: every file, all of one generation.
    ASSERT_TRUE(fs::is_directory(out)) << "generation " << generation;
    const std::string g = get(out / owned[0]);
    for (const auto& n : owned) ASSERT_EQ(get(out / n), g) << n << " after killing generation " << generation;
    seen.insert(g);
  }
  EXPECT_GT(seen.size(), 3u) << "the kills never let a job finish: the test did not probe the commit";
  EXPECT_LT(completedByKillTime, 100) << "no job was killed";
  { OutputStaging cleanup(out, owned); }  // a later run clears every killed run's staging
  EXPECT_EQ(countPrefixed(root, ".out.staging-"), 0);
}
