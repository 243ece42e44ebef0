#include "core/node_selection.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include "core/error.h"

namespace brainshift {
namespace {

template <class Pred>
NodeSet select(const TetMesh& m, Pred keep) {
  NodeSet out;
  for (int i = 0; i < m.nodeCount(); ++i)
    if (keep(m.X.col(i))) out.push_back(i);
  return out;
}

NodeSet sortedUnique(NodeSet v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

}  // namespace

NodeSet nodesOnInterface(const TetMesh& m, int a, int b) {
  NodeSet out;
  for (Eigen::Index f = 0; f < m.facets.cols(); ++f) {
    const int l0 = m.facetLabels(0, f), l1 = m.facetLabels(1, f);
    if ((l0 == a && l1 == b) || (l0 == b && l1 == a))
      for (int c = 0; c < 3; ++c) out.push_back(m.facets(c, f));
  }
  return sortedUnique(std::move(out));
}

NodeSet exteriorNodes(const TetMesh& m) {
  NodeSet out;
  for (Eigen::Index f = 0; f < m.facets.cols(); ++f)
    if (m.facetLabels(1, f) == 0)
      for (int c = 0; c < 3; ++c) out.push_back(m.facets(c, f));
  return sortedUnique(std::move(out));
}

NodeSet nodesOfLabel(const TetMesh& m, int label) {
  NodeSet out;
  for (int t = 0; t < m.tetCount(); ++t)
    if (m.labels[t] == label)
      for (int c = 0; c < 4; ++c) out.push_back(m.tets(c, t));
  return sortedUnique(std::move(out));
}

NodeSet nodesInBox(const TetMesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return select(m, [&](const auto& x) { return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all(); });
}

NodeSet nodesInSphere(const TetMesh& m, const Eigen::Vector3d& c, double r) {
  return select(m, [&](const auto& x) { return (x - c).squaredNorm() <= r * r; });
}

NodeSet nodesOnPlaneSide(const TetMesh& m, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  return select(m, [&](const auto& x) { return (x - p).dot(n) >= 0; });
}

NodeSet intersectNodes(const NodeSet& a, const NodeSet& b) {
  NodeSet out;
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}
NodeSet uniteNodes(const NodeSet& a, const NodeSet& b) {
  NodeSet out;
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}
NodeSet subtractNodes(const NodeSet& a, const NodeSet& b) {
  NodeSet out;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

NodeDisplacements readNodeDisplacements(const std::filesystem::path& path, int nodeCount) {
  std::ifstream in(path);
  if (!in) throw InputError("node-displacement file not found or unreadable: " + path.string());
  NodeDisplacements out;
  std::vector<Eigen::Vector3d> u;
  std::set<int> seen;
  std::string line;
  for (int lineNo = 1; std::getline(in, line); ++lineNo) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ss(line);
    std::string first;
    if (!(ss >> first)) continue;  // blank
    const std::string where = path.string() + ":" + std::to_string(lineNo) + ": ";
    long id;
    try {
      std::size_t used = 0;
      id = std::stol(first, &used);
      if (used != first.size()) throw std::invalid_argument(first);
    } catch (const std::exception&) {
      if (out.ids.empty() && u.empty() && lineNo == 1) continue;  // header line
      throw InputError(where + "expected a node id, got '" + first + "'");
    }
    Eigen::Vector3d d;
    if (!(ss >> d[0] >> d[1] >> d[2])) throw InputError(where + "expected 'id ux uy uz'");
    std::string extra;
    if (ss >> extra) throw InputError(where + "unexpected '" + extra + "' after 'id ux uy uz'");
    if (!d.allFinite()) throw InputError(where + "non-finite displacement");
    if (id < 0 || id >= nodeCount)
      throw InputError(where + "node id " + std::to_string(id) + " outside the mesh (0.." +
                       std::to_string(nodeCount - 1) + ")");
    if (!seen.insert(static_cast<int>(id)).second)
      throw InputError(where + "node id " + std::to_string(id) + " given twice");
    out.ids.push_back(static_cast<int>(id));
    u.push_back(d);
  }
  if (out.ids.empty()) throw InputError("node-displacement file has no entries: " + path.string());
  out.u.resize(3, static_cast<Eigen::Index>(u.size()));
  for (std::size_t i = 0; i < u.size(); ++i) out.u.col(static_cast<Eigen::Index>(i)) = u[i];
  return out;
}

}  // namespace brainshift
