#pragma once
// Race-free parallel schedule for element loops that scatter into nodal arrays.
//
// Elements are ordered along a Morton curve and cut into one contiguous part per thread.
// Elements all of whose nodes belong only to their own part are *private*: the thread
// adds their contributions straight into the nodal array. The thin layer of elements
// touching a node shared between parts is the *interface*: its contributions go to a
// per-element buffer, summed afterwards node by node through a precomputed
// node → (element, corner) CSR table. One pass therefore needs a single barrier, and no
// atomics. Within every part elements are grouped by region, so material dispatch
// happens once per range, not per element. (The averaged-pressure volume pass writes one
// value per element and gathers per slot: it reuses only the split, not the buffers.)
#include <Eigen/Core>
#include <vector>

namespace brainshift {

struct ElementSchedule {
  /// Contiguous kernel slots [begin, end) of one region.
  struct Range {
    int begin, end, region;
  };
  int threads = 1;                                 ///< thread count the schedule was built for
  int nodesPerElement = 4;                         ///< K
  std::vector<int> order;                          ///< kernel slot k holds element order[k]
  std::vector<std::vector<Range>> privateRanges;   ///< per thread: elements touching only its nodes
  std::vector<std::vector<Range>> interfaceRanges; ///< per thread: interface elements (buffered)
  int interfaceBegin = 0;                          ///< interface elements are kernel slots [interfaceBegin, M)
  std::vector<int> gatherNode;                     ///< nodes touched by interface elements
  std::vector<int> gatherStart;                    ///< CSR row starts into gatherEntry (size gatherNode + 1)
  std::vector<int> gatherEntry;                    ///< (k − interfaceBegin)·K + corner
  int interfaceCount() const { return static_cast<int>(order.size()) - interfaceBegin; }
};

/// Builds the schedule. elements: K×M node ids; region: M region ids (≥ 0);
/// centroids: 3×M (for the Morton order); threads ≥ 1.
ElementSchedule buildElementSchedule(const Eigen::Ref<const Eigen::MatrixXi>& elements,
                                     const Eigen::VectorXi& region, int nodeCount,
                                     const Eigen::Matrix3Xd& centroids, int threads);

}  // namespace brainshift
