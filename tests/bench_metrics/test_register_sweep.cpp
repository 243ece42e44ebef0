// tools/bench/register_sweep and register_tables: the configuration list (unique names, the
// peer right after register's default row, every register run sized), and the CSV and
// Markdown of a hand-made pair of runs (one row each, the peer's ratio line).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "register_sweep.h"
#include "register_tables.h"

namespace brainshift::bench {
namespace {

using SweepRun = Run;  // inside a TEST body, Run names testing::Test::Run

std::vector<std::string> names(const std::vector<Config>& configs) {
  std::vector<std::string> v;
  for (const Config& c : configs) v.push_back(c.name);
  return v;
}

TEST(BenchRegisterSweep, NamesAreUniqueAndThePeerFollowsTheDefault) {
  const std::vector<Config> configs = sweepConfigs(2.0, {6, 5, 4});
  const std::vector<std::string> n = names(configs);
  EXPECT_EQ(std::set<std::string>(n.begin(), n.end()).size(), n.size());
  ASSERT_GE(n.size(), 5u);
  EXPECT_EQ(n[0], "reference");
  EXPECT_EQ(n[1], "mesh_6");
  EXPECT_EQ(n[2], kDefaultRun);
  EXPECT_EQ(n[3], "elastix_ncc");
  EXPECT_EQ(n[4], "mesh_4");
  for (const Config& c : configs) {
    if (c.group == "peer") continue;
    SCOPED_TRACE(c.name);
    ASSERT_GE(c.args.size(), 2u);
    EXPECT_EQ(c.args[0], "--mesh-size-mm");
  }
}

TEST(BenchRegisterSweep, WithoutTheDefaultRowThePeerEndsTheMeshGroup) {
  const std::vector<std::string> n = names(sweepConfigs(3.0, {6, 4}));
  ASSERT_GE(n.size(), 4u);
  EXPECT_EQ(n[1], "mesh_6");
  EXPECT_EQ(n[2], "mesh_4");
  EXPECT_EQ(n[3], "elastix_ncc");
}

// A scored run with the given name, group, wall time and tumour/ventricle COG errors.
Run scoredRun(const std::string& name, const std::string& group, double wallS, double cogMm) {
  Run r;
  r.c.name = name;
  r.c.group = group;
  r.ok = true;
  r.status = "done";
  r.wallS = wallS;
  r.stage = {{"solve", wallS / 2}, {"mesh", wallS / 2}};
  for (const char* s : {"tumour", "ventricles"}) {
    StructureMetrics m;
    m.name = s;
    m.cogErrorVsTruthMm = m.cogErrorVsObservedMm = cogMm;
    r.m.structures.push_back(m);
  }
  return r;
}

TEST(BenchRegisterTables, CsvAndMarkdownRowsAndPeerRatio) {
  const std::vector<SweepRun> runs{scoredRun(kDefaultRun, "mesh", 2.0, 0.5), scoredRun("elastix_ncc", "peer", 6.0, 1.5)};
  const std::string csv = sweepCsv(runs);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(csv.find("\nmesh,mesh_5,"), std::string::npos);
  const std::string md = sweepMarkdown(runs, {"--parenchyma", "bimodular"});
  EXPECT_NE(md.find("| mesh | "), std::string::npos);
  EXPECT_NE(md.find("| peer | "), std::string::npos);
  EXPECT_NE(md.find("`--parenchyma bimodular`"), std::string::npos);
  EXPECT_NE(md.find("process wall times: **3.00×**"), std::string::npos);
  EXPECT_NE(md.find("tumour 0.500 / 1.500 mm"), std::string::npos);
}

TEST(BenchRegisterTables, NoPeerRatioWithoutTheDefaultRow) {
  const std::vector<SweepRun> runs{scoredRun("mesh_6", "mesh", 2.0, 0.5), scoredRun("elastix_ncc", "peer", 6.0, 1.5)};
  EXPECT_EQ(sweepMarkdown(runs, {}).find("Peer, same run"), std::string::npos);
}

}  // namespace
}  // namespace brainshift::bench
