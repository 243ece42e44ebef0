#include "fem/element_schedule.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>

#include "core/morton.h"

namespace brainshift {

namespace {
// Appends `elems` (already in Morton order) to `order`, grouped by region, as ranges of
// at most `chunk` elements.
std::vector<ElementSchedule::Range> appendGrouped(std::vector<int> elems, const Eigen::VectorXi& region,
                                                  std::vector<int>& order, int chunk) {
  std::stable_sort(elems.begin(), elems.end(), [&](int a, int b) { return region[a] < region[b]; });
  std::vector<ElementSchedule::Range> ranges;
  std::size_t i = 0;
  while (i < elems.size()) {
    const int r = region[elems[i]];
    const int begin = static_cast<int>(order.size());
    while (i < elems.size() && region[elems[i]] == r && static_cast<int>(order.size()) - begin < chunk)
      order.push_back(elems[i++]);
    ranges.push_back({begin, static_cast<int>(order.size()), r});
  }
  return ranges;
}
}  // namespace

ElementSchedule buildElementSchedule(const Eigen::Ref<const Eigen::MatrixXi>& elements,
                                     const Eigen::VectorXi& region, int nodeCount,
                                     const Eigen::Matrix3Xd& centroids, int threads) {
  const int K = static_cast<int>(elements.rows()), M = static_cast<int>(elements.cols());
  ElementSchedule s;
  s.threads = std::max(1, threads);
  const int T = s.threads;
  std::vector<int> byMorton(static_cast<std::size_t>(M));
  std::iota(byMorton.begin(), byMorton.end(), 0);
  if (M > 0) {
    const std::vector<std::uint64_t> key = mortonKeys(centroids);
    std::stable_sort(byMorton.begin(), byMorton.end(), [&](int a, int b) { return key[a] < key[b]; });
  }
  // Part of each element, and owner of each node: the part of the first element along the
  // curve that uses it. Then only the elements of a later part that touch an earlier
  // part's nodes are interface, one layer at each cut (counting every node touched by
  // two parts as shared made two layers: 17 % of the phantom's tets instead of ~9 %).
  std::vector<int> part(static_cast<std::size_t>(M));
  for (int i = 0; i < M; ++i) part[byMorton[i]] = static_cast<int>(static_cast<long long>(i) * T / std::max(M, 1));
  std::vector<int> owner(static_cast<std::size_t>(nodeCount), -1);
  for (int e : byMorton)
    for (int k = 0; k < K; ++k) {
      int& o = owner[elements(k, e)];
      if (o == -1) o = part[e];
    }
  std::vector<std::vector<int>> privateElems(static_cast<std::size_t>(T)), interfaceElems(static_cast<std::size_t>(T));
  for (int e : byMorton) {
    bool priv = true;
    for (int k = 0; k < K; ++k) priv = priv && owner[elements(k, e)] == part[e];
    (priv ? privateElems : interfaceElems)[part[e]].push_back(e);
  }
  s.nodesPerElement = K;
  s.order.reserve(static_cast<std::size_t>(M));
  for (int t = 0; t < T; ++t) s.privateRanges.push_back(appendGrouped(privateElems[t], region, s.order, 1 << 30));
  s.interfaceBegin = static_cast<int>(s.order.size());
  for (int t = 0; t < T; ++t) s.interfaceRanges.push_back(appendGrouped(interfaceElems[t], region, s.order, 1 << 30));
  // node → (interface element, corner) table
  std::vector<int> count(static_cast<std::size_t>(nodeCount), 0);
  for (int k = s.interfaceBegin; k < M; ++k)
    for (int c = 0; c < K; ++c) ++count[elements(c, s.order[k])];
  std::vector<int> row(static_cast<std::size_t>(nodeCount), -1);
  s.gatherStart.push_back(0);
  for (int n = 0; n < nodeCount; ++n)
    if (count[n]) {
      row[n] = static_cast<int>(s.gatherNode.size());
      s.gatherNode.push_back(n);
      s.gatherStart.push_back(s.gatherStart.back() + count[n]);
    }
  s.gatherEntry.assign(static_cast<std::size_t>(s.gatherStart.back()), 0);
  std::vector<int> fill(s.gatherStart.begin(), s.gatherStart.end() - 1);
  for (int k = s.interfaceBegin; k < M; ++k)
    for (int c = 0; c < K; ++c) s.gatherEntry[fill[row[elements(c, s.order[k])]]++] = (k - s.interfaceBegin) * K + c;
  return s;
}

}  // namespace brainshift
