#include "mesh/mesh_quality.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace brainshift {
namespace {

struct TetShape {
  double minDih, maxDih, radiusEdge, volume, meanEdge;
};

// Dihedral angle along edge (a,b) between faces (a,b,c) and (a,b,d):
// the angle between the face normals seen along the edge.
TetShape shape(const TetMesh& m, int t) {
  Eigen::Vector3d p[4];
  for (int a = 0; a < 4; ++a) p[a] = m.X.col(m.tets(a, t));
  static constexpr int kEdge[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                      {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
  TetShape s{180, 0, 0, tetVolume(m, t), 0};
  double minEdge = INFINITY;
  for (const auto& e : kEdge) {
    const Eigen::Vector3d axis = (p[e[1]] - p[e[0]]).normalized();
    Eigen::Vector3d u = p[e[2]] - p[e[0]], v = p[e[3]] - p[e[0]];
    u -= u.dot(axis) * axis;
    v -= v.dot(axis) * axis;
    const double ang = std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / M_PI;
    s.minDih = std::min(s.minDih, ang);
    s.maxDih = std::max(s.maxDih, ang);
    const double len = (p[e[1]] - p[e[0]]).norm();
    minEdge = std::min(minEdge, len);
    s.meanEdge += len / 6.0;
  }
  // Circumcentre c solves 2 (p_i − p_0)·c' = |p_i − p_0|², c' = c − p_0.
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  for (int i = 0; i < 3; ++i) {
    A.row(i) = 2.0 * (p[i + 1] - p[0]).transpose();
    b[i] = (p[i + 1] - p[0]).squaredNorm();
  }
  const double R = std::abs(A.determinant()) > 0 ? A.partialPivLu().solve(b).norm() : INFINITY;
  s.radiusEdge = R / minEdge;
  return s;
}

}  // namespace

Eigen::VectorXd minDihedralPerTet(const TetMesh& mesh) {
  Eigen::VectorXd q(mesh.tetCount());
  for (int t = 0; t < mesh.tetCount(); ++t) q[t] = shape(mesh, t).minDih;
  return q;
}

MeshQuality measureQuality(const TetMesh& mesh, const LabelImage* labels) {
  MeshQuality q;
  q.nodes = mesh.nodeCount();
  q.tets = mesh.tetCount();
  q.facets = static_cast<int>(mesh.facets.cols());
  q.minDihedralDeg = q.tets ? 180 : 0;
  double sumRE = 0;
  for (int t = 0; t < q.tets; ++t) {
    const TetShape s = shape(mesh, t);
    auto& lv = q.perLabel[mesh.labels[t]];
    ++lv.tets;
    lv.meshMm3 += s.volume;
    if (s.minDih < q.minDihedralDeg) {
      q.minDihedralDeg = s.minDih;
      q.worstTet = t;
    }
    q.maxDihedralDeg = std::max(q.maxDihedralDeg, s.maxDih);
    q.below5Deg += s.minDih < 5;
    q.below10Deg += s.minDih < 10;
    q.maxRadiusEdge = std::max(q.maxRadiusEdge, s.radiusEdge);
    sumRE += s.radiusEdge;
    q.invalidTets += !(s.volume > 1e-9 * s.meanEdge * s.meanEdge * s.meanEdge);
  }
  q.meanRadiusEdge = q.tets ? sumRE / q.tets : 0;
  if (labels) {
    std::map<int, std::size_t> count;
    for (Label v : labels->data) ++count[v];
    for (auto& [l, lv] : q.perLabel)
      lv.voxelMm3 = static_cast<double>(count[l]) * labels->geometry.voxelVolume();
  }
  return q;
}

std::string formatQuality(const MeshQuality& q) {
  std::ostringstream o;
  char buf[256];
  std::snprintf(buf, sizeof buf, "nodes %d, tets %d, boundary/interface facets %d\n", q.nodes,
                q.tets, q.facets);
  o << buf << "label      tets   mesh mL  voxel mL  diff %\n";
  for (const auto& [l, lv] : q.perLabel) {
    if (lv.voxelMm3 > 0)
      std::snprintf(buf, sizeof buf, "%5d %9d %9.2f %9.2f %+7.2f\n", l, lv.tets, lv.meshMm3 / 1e3,
                    lv.voxelMm3 / 1e3, 100.0 * (lv.meshMm3 - lv.voxelMm3) / lv.voxelMm3);
    else
      std::snprintf(buf, sizeof buf, "%5d %9d %9.2f %9s %7s\n", l, lv.tets, lv.meshMm3 / 1e3, "-", "-");
    o << buf;
  }
  std::snprintf(buf, sizeof buf,
                "dihedral angle min %.2f deg, max %.2f deg; tets below 5 deg: %d, below 10 deg: %d\n"
                "radius-edge ratio max %.3f, mean %.3f; inverted or flat tets: %d\n",
                q.minDihedralDeg, q.maxDihedralDeg, q.below5Deg, q.below10Deg, q.maxRadiusEdge,
                q.meanRadiusEdge, q.invalidTets);
  o << buf;
  return o.str();
}

}  // namespace brainshift
