#include <gtest/gtest.h>

#include <set>

#include "fem/box_mesh.h"
#include "fem/element_schedule.h"

using namespace brainshift;

namespace {
Eigen::Matrix3Xd centroids(const TetMesh& m) {
  Eigen::Matrix3Xd c(3, m.tetCount());
  for (int t = 0; t < m.tetCount(); ++t)
    c.col(t) = 0.25 * (m.X.col(m.tets(0, t)) + m.X.col(m.tets(1, t)) + m.X.col(m.tets(2, t)) + m.X.col(m.tets(3, t)));
  return c;
}
}  // namespace

TEST(ElementSchedule, PhasesAreRaceFreeAndCoverEveryElementOnce) {
  BoxMeshOptions o;
  o.nx = o.ny = o.nz = 6;
  TetMesh m = boxMesh(o);
  for (int t = 0; t < m.tetCount(); ++t) m.labels[t] = m.X(0, m.tets(0, t)) < 5 ? 0 : 1;  // two regions
  for (int threads : {1, 2, 3, 4}) {
    const ElementSchedule s = buildElementSchedule(m.tets, m.labels, m.nodeCount(), centroids(m), threads);
    std::vector<int> seen(static_cast<std::size_t>(m.tetCount()), 0);
    for (int e : s.order) ++seen[e];
    for (int c : seen) EXPECT_EQ(c, 1);
    auto nodesOf = [&](const std::vector<ElementSchedule::Range>& rs) {
      std::set<int> n;
      for (const auto& r : rs)
        for (int k = r.begin; k < r.end; ++k) {
          EXPECT_EQ(m.labels[s.order[k]], r.region);
          for (int c = 0; c < 4; ++c) n.insert(m.tets(c, s.order[k]));
        }
      return n;
    };
    // private sets of different threads share no node
    std::vector<std::set<int>> priv;
    for (const auto& rs : s.privateRanges) priv.push_back(nodesOf(rs));
    for (int a = 0; a < threads; ++a)
      for (int b = a + 1; b < threads; ++b)
        for (int n : priv[a]) EXPECT_EQ(priv[b].count(n), 0u) << "threads " << threads;
    // the gather table lists every (interface element, corner) exactly once, under its node
    int ninterface = 0;
    for (const auto& rs : s.interfaceRanges)
      for (const auto& r : rs) {
        EXPECT_GE(r.begin, s.interfaceBegin);
        ninterface += r.end - r.begin;
      }
    EXPECT_EQ(ninterface, s.interfaceCount());
    EXPECT_EQ(static_cast<int>(s.gatherEntry.size()), 4 * ninterface);
    std::vector<int> hits(s.gatherEntry.size(), 0);
    for (std::size_t row = 0; row < s.gatherNode.size(); ++row)
      for (int e = s.gatherStart[row]; e < s.gatherStart[row + 1]; ++e) {
        const int entry = s.gatherEntry[e];
        ++hits[entry];
        EXPECT_EQ(m.tets(entry % 4, s.order[s.interfaceBegin + entry / 4]), s.gatherNode[row]);
      }
    for (int h : hits) EXPECT_EQ(h, 1);
    if (threads == 1) {
      EXPECT_EQ(ninterface, 0);
    } else if (threads == 2) {
      EXPECT_LT(ninterface, m.tetCount() / 2);  // a layer, not the bulk
    }
    // nodes belong to the first part along the curve that uses them, so the first part's
    // elements are all private and the interface is one layer, on the later side of a cut
    if (threads > 1) {
      int firstPartInterface = 0;
      for (const auto& r : s.interfaceRanges[0]) firstPartInterface += r.end - r.begin;
      EXPECT_EQ(firstPartInterface, 0) << "threads " << threads;
    }
  }
}
