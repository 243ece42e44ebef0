#include "pipeline/intraop_evidence.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "core/error.h"
#include "core/node_selection.h"
#include "image/image_io.h"
#include "mesh/label_surface.h"
#include "mesh/surface_io.h"
#include "mesh/surface_projection.h"
#include "mesh/surface_smoothing.h"
#include "report/markups_io.h"

namespace brainshift {

namespace {
std::string mm(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

// Barycentric coordinates of x in tet t (reference configuration).
Eigen::Vector4d barycentric(const TetMesh& mesh, int t, const Eigen::Vector3d& x) {
  const Eigen::Vector3d X0 = mesh.X.col(mesh.tets(0, t));
  Eigen::Matrix3d D;
  for (int a = 0; a < 3; ++a) D.col(a) = mesh.X.col(mesh.tets(a + 1, t)) - X0;
  const Eigen::Vector3d b = D.inverse() * (x - X0);
  return {1 - b.sum(), b[0], b[1], b[2]};
}

// Vertex nearest to x among the tet containing x; −1 when x lies in no tet.
int containingVertex(const TetMesh& mesh, const Eigen::Vector3d& x) {
  for (int t = 0; t < mesh.tetCount(); ++t) {
    const Eigen::Vector4d b = barycentric(mesh, t, x);
    if (b.minCoeff() >= -1e-9) {
      Eigen::Index best;
      b.maxCoeff(&best);
      return mesh.tets(static_cast<int>(best), t);
    }
  }
  return -1;
}
}  // namespace

EvidenceLoads evidenceLoads(const IntraopEvidence& ev, const TetMesh& mesh, const EvidenceOptions& opt) {
  if (ev.empty()) throw InputError("no intraop evidence given (a surface, landmark pairs or a node-displacement file)");
  std::map<int, Eigen::Vector3d> driven;  // node → displacement; later evidence overrides
  EvidenceLoads out;
  // Displacements read off a surface carry its faceting and the projection's noise at the
  // scale of its triangles; on a fine mesh neighbouring nodes would sample that noise as
  // strain (squashed rim tets). Smooth them on a fixed length scale, the mesh's size aside.
  auto smoothInto = [&](const std::vector<std::pair<int, Eigen::Vector3d>>& nodeU) {
    const auto n = static_cast<Eigen::Index>(nodeU.size());
    Eigen::Matrix3Xd X(3, n), d(3, n);
    for (Eigen::Index k = 0; k < n; ++k) {
      X.col(k) = mesh.X.col(nodeU[static_cast<std::size_t>(k)].first);
      d.col(k) = nodeU[static_cast<std::size_t>(k)].second;
    }
    const Eigen::Matrix3Xd s = movingLeastSquares(X, d, opt.smoothingMm);
    for (Eigen::Index k = 0; k < n; ++k) driven[nodeU[static_cast<std::size_t>(k)].first] = s.col(k);
  };
  auto smoothed = [&] { return opt.smoothingMm > 0 ? ", smoothed with σ = " + mm(opt.smoothingMm) + " mm" : std::string(); };

  if (!ev.brainLabelmap.empty()) {
    const LabelImage L = readLabelImage(ev.brainLabelmap);
    // The brain: the labels asked for, else the meshed ones (the preop's, numbered alike).
    const std::set<Label> brainLabels =
        !opt.brainLabels.empty() ? opt.brainLabels : std::set<Label>(mesh.labels.data(), mesh.labels.data() + mesh.labels.size());
    const TriangleSurface s = labelSurface(L, brainLabels, opt.labelSmoothingMm, ev.brainLabelmap.string());
    const std::vector<int> nodes = exteriorNodes(mesh);
    Eigen::Matrix3Xd P(3, static_cast<Eigen::Index>(nodes.size()));
    for (std::size_t k = 0; k < nodes.size(); ++k) P.col(static_cast<Eigen::Index>(k)) = mesh.X.col(nodes[k]);
    const std::vector<SurfaceProjection> proj = projectOntoSurface(P, s);
    const ImageGeometry& g = L.geometry;
    double maxShift = 0;
    std::vector<std::pair<int, Eigen::Vector3d>> nodeU;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      if (proj[k].onBoundary || proj[k].distance <= opt.labelGapMm || proj[k].distance > opt.maxProjectionMm) continue;
      const Eigen::Vector3d ijk = g.physicalToIndex(P.col(static_cast<Eigen::Index>(k)));
      const int i = static_cast<int>(std::lround(ijk.x())), j = static_cast<int>(std::lround(ijk.y())),
                kk = static_cast<int>(std::lround(ijk.z()));
      if (i < 0 || j < 0 || kk < 0 || i >= g.size[0] || j >= g.size[1] || kk >= g.size[2]) continue;  // not seen
      if (brainLabels.count(L.data[g.linear(i, j, kk)])) continue;  // still brain there: contact's job
      nodeU.emplace_back(nodes[k], proj[k].closest - P.col(static_cast<Eigen::Index>(k)));
      maxShift = std::max(maxShift, proj[k].distance);
      ++out.labelmapNodes;
    }
    smoothInto(nodeU);
    if (out.labelmapNodes == 0)
      throw InputError(ev.brainLabelmap.string() + ": the intraop brain outline does not leave the preop one by more "
                       "than " + mm(opt.labelGapMm) + " mm anywhere: no exterior node to drive");
    out.summary.push_back("labelmap " + ev.brainLabelmap.filename().string() + ": " +
                          std::to_string(out.labelmapNodes) +
                          " exterior nodes the brain outline left moved onto it (closest point, max " + mm(maxShift) +
                          " mm" + smoothed() + ")");
  }

  if (!ev.surface.empty()) {
    const TriangleSurface s = readSurface(ev.surface);
    const std::vector<int> nodes = exteriorNodes(mesh);
    Eigen::Matrix3Xd P(3, static_cast<Eigen::Index>(nodes.size()));
    for (std::size_t k = 0; k < nodes.size(); ++k) P.col(static_cast<Eigen::Index>(k)) = mesh.X.col(nodes[k]);
    const bool alongNormal = opt.projection == SurfaceProjectionMode::MeanNormal;
    if (alongNormal) {
      // Below this, facets facing opposite ways cancel and n̄ is numerical noise: every node
      // would move along an arbitrary direction.
      constexpr double kMinNormalCoherence = 0.1;
      const double coherence = normalCoherence(s);
      if (!(coherence >= kMinNormalCoherence))
        throw InputError(ev.surface.string() + ": its facets' orientations cancel (|area-weighted mean unit normal| = " +
                         mm(coherence) + ", below " + mm(kMinNormalCoherence) +
                         "): inconsistent or reversed facets, or no area; the mean normal to project along is "
                         "undefined");
    }
    // Closest-point projection does not use n̄, but needs triangles with area.
    double area2 = 0;
    for (Eigen::Index f = 0; f < s.F.cols(); ++f)
      area2 += (s.V.col(s.F(1, f)) - s.V.col(s.F(0, f))).cross(s.V.col(s.F(2, f)) - s.V.col(s.F(0, f))).norm();
    if (!(area2 > 0)) throw InputError(ev.surface.string() + ": surface has no area");
    const Eigen::Vector3d nBar = alongNormal ? meanNormal(s) : Eigen::Vector3d::UnitZ();
    const std::vector<SurfaceProjection> proj =
        alongNormal ? projectAlongDirection(P, s, nBar) : projectOntoSurface(P, s);
    // Outward normals of the exterior nodes (area-weighted facet normals).
    std::map<int, Eigen::Vector3d> normal;
    for (Eigen::Index f = 0; f < mesh.facets.cols(); ++f) {
      if (mesh.facetLabels(1, f) != 0) continue;
      const Eigen::Vector3d a = mesh.X.col(mesh.facets(0, f)), b = mesh.X.col(mesh.facets(1, f)),
                            c = mesh.X.col(mesh.facets(2, f));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      for (int k = 0; k < 3; ++k) normal.try_emplace(mesh.facets(k, f), Eigen::Vector3d::Zero()).first->second += n;
    }
    const double cosMax = std::cos(opt.maxGrazingDeg * M_PI / 180);
    double maxShift = 0;
    int grazing = 0;
    std::vector<std::pair<int, Eigen::Vector3d>> nodeU;
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      if (proj[k].onBoundary || proj[k].distance > opt.maxProjectionMm) continue;
      // A line along n̄ that grazes the brain surface (steep sides of the exposure) meets
      // the intraop surface far from the node's true image: leave such nodes to contact.
      if (alongNormal && std::abs(normal[nodes[k]].normalized().dot(nBar)) < cosMax) {
        ++grazing;
        continue;
      }
      nodeU.emplace_back(nodes[k], proj[k].closest - mesh.X.col(nodes[k]));
      maxShift = std::max(maxShift, proj[k].distance);
      ++out.surfaceNodes;
    }
    smoothInto(nodeU);
    if (out.surfaceNodes == 0)
      throw InputError(ev.surface.string() + ": the intraop surface does not touch the brain: no exterior node of the "
                       "preop mesh projects onto it within " + mm(opt.maxProjectionMm) + " mm");
    out.summary.push_back("surface " + ev.surface.filename().string() + ": " + std::to_string(out.surfaceNodes) +
                          " exterior nodes moved onto it (" +
                          (alongNormal ? "along its mean normal" : "closest point") + ", max " + mm(maxShift) + " mm" +
                          smoothed() +
                          (grazing ? ", " + std::to_string(grazing) + " grazing nodes left to contact" : "") + ")");
  }

  if (!ev.preopLandmarks.empty() || !ev.intraopLandmarks.empty()) {
    if (ev.preopLandmarks.empty() || ev.intraopLandmarks.empty())
      throw InputError("landmarks: both the preop and the intraop landmark files are needed (got only " +
                       (ev.preopLandmarks.empty() ? ev.intraopLandmarks : ev.preopLandmarks).string() + ")");
    const PointList pre = readPointList(ev.preopLandmarks), intra = readPointList(ev.intraopLandmarks);
    if (pre.points.size() != intra.points.size() || pre.points.empty())
      throw InputError(ev.intraopLandmarks.string() + ": " + std::to_string(intra.points.size()) +
                       " landmarks do not pair with the " + std::to_string(pre.points.size()) + " of " +
                       ev.preopLandmarks.string());
    // Pair by label when labels are unique in both lists, else by order.
    std::map<std::string, std::size_t> byLabel;
    for (std::size_t k = 0; k < intra.points.size(); ++k) byLabel[intra.points[k].label] = k;
    const bool useLabels = byLabel.size() == intra.points.size() && !byLabel.count("");
    std::set<int> used;
    for (std::size_t k = 0; k < pre.points.size(); ++k) {
      std::size_t j = k;
      if (useLabels) {
        const auto it = byLabel.find(pre.points[k].label);
        if (it == byLabel.end())
          throw InputError(ev.intraopLandmarks.string() + ": no landmark labelled '" + pre.points[k].label + "'");
        j = it->second;
      }
      const Eigen::Vector3d p = pre.points[k].lps;
      const int node = containingVertex(mesh, p);
      if (node < 0)
        throw InputError(ev.preopLandmarks.string() + ": landmark '" + pre.points[k].label + "' at LPS (" +
                         std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) +
                         ") lies outside the brain mesh");
      if (!used.insert(node).second)
        throw InputError(ev.preopLandmarks.string() + ": landmarks '" + pre.points[k].label +
                         "' and another share mesh node " + std::to_string(node) + " (closer than the mesh size)");
      driven[node] = intra.points[j].lps - p;
      ++out.landmarkNodes;
    }
    out.summary.push_back("landmarks " + ev.preopLandmarks.filename().string() + " → " +
                          ev.intraopLandmarks.filename().string() + ": " + std::to_string(out.landmarkNodes) +
                          " nodes (paired by " + (useLabels ? "label" : "order") + ")");
  }

  if (!ev.nodeDisplacements.empty()) {
    const NodeDisplacements nd = readNodeDisplacements(ev.nodeDisplacements, mesh.nodeCount());
    for (std::size_t k = 0; k < nd.ids.size(); ++k) driven[nd.ids[k]] = nd.u.col(static_cast<Eigen::Index>(k));
    out.fileNodes = static_cast<int>(nd.ids.size());
    out.summary.push_back("node displacements " + ev.nodeDisplacements.filename().string() + ": " +
                          std::to_string(out.fileNodes) + " nodes");
  }

  // A tet whose four nodes are all driven cannot adapt: where the evidence would squash it
  // (J = det F < minDrivenJ, e.g. a flat tet of surface nodes at the edge of the exposure,
  // projected by different amounts) its nodes are left to the model (contact) instead.
  // A tet with three driven nodes is checked with its free node moved by their mean (a
  // heuristic: the free node is assumed to follow the face). A driven face sheared across a
  // thin tet (the exposure's edge on fine meshes) inverted it on the load ramp in the 2 mm
  // default case (element 297 877), with either mass scaling.
  int dropped = 0;
  for (bool again = true; again;) {
    again = false;
    for (int t = 0; t < mesh.tetCount(); ++t) {
      Eigen::Vector3d d[4];
      int count = 0, free = -1;
      for (int a = 0; a < 4; ++a) {
        const auto it = driven.find(mesh.tets(a, t));
        if (it != driven.end()) d[a] = it->second, ++count;
        else free = a;
      }
      if (count < 3) continue;
      if (free >= 0) {
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (int a = 0; a < 4; ++a)
          if (a != free) mean += d[a] / 3.0;
        d[free] = mean;
      }
      Eigen::Matrix3d D0, D1;
      const int n0 = mesh.tets(0, t);
      for (int a = 1; a < 4; ++a) {
        const int n = mesh.tets(a, t);
        D0.col(a - 1) = mesh.X.col(n) - mesh.X.col(n0);
        D1.col(a - 1) = D0.col(a - 1) + d[a] - d[0];
      }
      if (D1.determinant() / D0.determinant() >= opt.minDrivenJ) continue;
      for (int a = 0; a < 4; ++a) dropped += static_cast<int>(driven.erase(mesh.tets(a, t)));
      again = true;
    }
  }
  if (dropped > 0 && driven.empty())
    throw InputError("intraop evidence: every driven node would squash a tet of driven nodes below J = " +
                     mm(opt.minDrivenJ) + ": nothing consistent to drive");
  if (dropped > 0)
    out.summary.push_back(std::to_string(dropped) + " nodes left undriven: the evidence would squash a tet of three or four "
                          "driven nodes below J = " + mm(opt.minDrivenJ));

  out.u.resize(3, static_cast<Eigen::Index>(driven.size()));
  for (const auto& [node, d] : driven) {
    out.u.col(static_cast<Eigen::Index>(out.ids.size())) = d;
    out.ids.push_back(node);
  }
  return out;
}

namespace {

// The physical (LPS) box of the voxels of `brainLabels` (voxel corners); empty without any.
Eigen::AlignedBox3d brainBox(const LabelImage& labels, const std::vector<Label>& brainLabels) {
  std::vector<bool> brain(65536, false);
  for (Label l : brainLabels) brain[l] = true;
  const auto& g = labels.geometry;
  Eigen::AlignedBox3i ijk;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        if (brain[labels.data[g.linear(i, j, k)]]) ijk.extend(Eigen::Vector3i(i, j, k));
  Eigen::AlignedBox3d box;
  if (ijk.isEmpty()) return box;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1 ? ijk.max().x() + 0.5 : ijk.min().x() - 0.5),
                                 (c & 2 ? ijk.max().y() + 0.5 : ijk.min().y() - 0.5),
                                 (c & 4 ? ijk.max().z() + 0.5 : ijk.min().z() - 0.5));
    box.extend(g.indexToPhysical(corner));
  }
  return box;
}

}  // namespace

void requireEvidenceNearBrain(const IntraopEvidence& ev, const LabelImage& labels, const std::vector<Label>& brainLabels,
                              const std::string& labelsSource, const EvidenceOptions& opt) {
  const Eigen::AlignedBox3d brain = brainBox(labels, brainLabels);
  if (brain.isEmpty()) return;  // requireLabels names the missing labels
  auto check = [&](const Eigen::Matrix3Xd& points, const std::filesystem::path& file) {
    if (points.cols() == 0) return;
    Eigen::AlignedBox3d box;
    for (Eigen::Index i = 0; i < points.cols(); ++i) box.extend(points.col(i));
    const double gap = box.exteriorDistance(brain);
    if (gap > opt.maxProjectionMm)
      throw InputError(file.string() + ": the evidence lies " + mm(gap) + " mm from the box of the brain's voxels in " +
                       labelsSource + " (more than the " + mm(opt.maxProjectionMm) +
                       " mm a node may move onto it): a file of another case or frame, or RAS coordinates read as LPS?");
  };
  if (!ev.surface.empty()) check(readSurface(ev.surface).V, ev.surface);
  if (!ev.preopLandmarks.empty()) {
    const PointList pre = readPointList(ev.preopLandmarks);
    Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(pre.points.size()));
    for (std::size_t i = 0; i < pre.points.size(); ++i) p.col(static_cast<Eigen::Index>(i)) = pre.points[i].lps;
    check(p, ev.preopLandmarks);
  }
}

}  // namespace brainshift
