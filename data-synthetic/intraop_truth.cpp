#include "intraop_truth.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"
#include "core/stopwatch.h"
#include "fem/dynamic_relaxation.h"
#include "fem/fe_model.h"
#include "materials/ogden.h"
#include "mesh/image_mesher.h"
#include "manifold_surface.h"
#include "mesh/rigid_surface_aabb.h"
#include "phantom.h"

namespace brainshift {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Radial and axial coordinates of X about the craniotomy axis through c.
struct AxisCoords {
  double rho, axial;
};
AxisCoords axisCoords(const Eigen::Vector3d& X, const Eigen::Vector3d& c, const Eigen::Vector3d& a) {
  const Eigen::Vector3d d = X - c;
  const double axial = d.dot(a);
  return {(d - axial * a).norm(), axial};
}

}  // namespace

Eigen::Matrix3Xd rigidMotionDisplacement(const RigidMotion& m, const Eigen::Matrix3Xd& X) {
  const double angle = m.rotationDeg.norm() * kPi / 180.0;
  const Eigen::Matrix3d R = angle > 0 ? Eigen::AngleAxisd(angle, m.rotationDeg.normalized()).toRotationMatrix()
                                      : Eigen::Matrix3d::Identity();
  const Eigen::Matrix3Xd rel = X.colwise() - kPhantomBrainCentre;
  return ((R - Eigen::Matrix3d::Identity()) * rel).colwise() + m.translationMm;
}

TruthSolution solveTruth(const LabelImage& preopLabels, const IntraopOptions& o) {
  validateIntraopOptions(o);
  TruthSolution s;
  const TruthModelOptions& mo = o.model;

  // Mesh: the brain labels at the truth resolution.
  const auto t0 = Clock::now();
  ImageMeshOptions mesher;
  mesher.sizeMm = mo.meshSizeMm;
  mesher.labels = {kParenchyma, kVentricles, kTumour, kBrainstem};
  s.mesh = meshLabelImage(preopLabels, mesher);
  s.meshSeconds = secondsSince(t0);
  const TetMesh& mesh = s.mesh;
  const int n = mesh.nodeCount();

  // Node roles from the exterior facets.
  std::vector<char> exterior(n, 0), cortexSurface(n, 0), brainstemSurface(n, 0);
  for (Eigen::Index f = 0; f < mesh.facets.cols(); ++f) {
    if (mesh.facetLabels(1, f) != 0) continue;
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.facets(c, f);
      exterior[v] = 1;
      if (mesh.facetLabels(0, f) == kParenchyma) cortexSurface[v] = 1;
      if (mesh.facetLabels(0, f) == kBrainstem) brainstemSurface[v] = 1;
    }
  }

  // Craniotomy centre: the cortex node nearest the axis among the outermost ones (within
  // one cell size of the outermost cortex node near the axis), so that one node gets the
  // full depth.
  s.axis = o.craniotomy.direction.normalized();
  const double r = o.craniotomy.radiusMm, h = std::max(2.0, mo.meshSizeMm);
  double outermost = -1e300;
  for (int v = 0; v < n; ++v) {
    if (!cortexSurface[v]) continue;
    const AxisCoords ac = axisCoords(mesh.X.col(v), kPhantomBrainCentre, s.axis);
    if (ac.rho < 2 * h && ac.axial > outermost) outermost = ac.axial;
  }
  if (outermost < 0)
    throw InputError("IntraopOptions.craniotomy.direction: the axis does not meet the brain's parenchyma surface");
  int centreNode = -1;
  double nearest = 1e300;
  for (int v = 0; v < n; ++v) {
    if (!cortexSurface[v]) continue;
    const AxisCoords ac = axisCoords(mesh.X.col(v), kPhantomBrainCentre, s.axis);
    if (ac.axial > outermost - h && ac.rho < nearest) nearest = ac.rho, centreNode = v;
  }
  s.centre = mesh.X.col(centreNode);

  // Loads: cortex under the opening sinks with a cos² profile, plus the rigid motion.
  const Eigen::Matrix3Xd rigid = rigidMotionDisplacement(o.rigid, mesh.X);
  BoundaryConditions bc;
  std::vector<char> driven(n, 0);
  for (int v = 0; v < n; ++v) {
    if (!cortexSurface[v]) continue;
    const AxisCoords ac = axisCoords(mesh.X.col(v), s.centre, s.axis);
    if (ac.rho >= r || ac.axial <= -r) continue;
    const double w = std::pow(std::cos(0.5 * kPi * ac.rho / r), 2);
    bc.prescribed.push_back({v, rigid.col(v) - o.craniotomy.depthMm * w * s.axis, {true, true, true}});
    s.cortexNodes.push_back(v);
    driven[v] = 1;
  }
  if (s.cortexNodes.empty())
    throw InputError("IntraopOptions.craniotomy.radiusMm: no cortex node lies under the craniotomy");
  double zmin = 1e300;
  for (int v = 0; v < n; ++v)
    if (brainstemSurface[v]) zmin = std::min(zmin, mesh.X(2, v));
  for (int v = 0; v < n; ++v) {
    if (!brainstemSurface[v] || driven[v] || mesh.X(2, v) > zmin + mo.brainstemEndMm) continue;
    bc.prescribed.push_back({v, rigid.col(v), {true, true, true}});
    s.brainstemNodes.push_back(v);
    driven[v] = 2;
  }
  if (s.brainstemNodes.empty()) throw InputError("preop labels: the truth mesh has no brainstem surface (label 4)");
  for (Eigen::Index f = 0; f < mesh.facets.cols(); ++f) {
    if (mesh.facetLabels(1, f) != 0 || mesh.facetLabels(0, f) != kParenchyma) continue;
    bool all = true;
    for (int c = 0; c < 3; ++c) all = all && driven[mesh.facets(c, f)] == 1;
    if (all) s.exposedFacets.push_back(static_cast<int>(f));
  }
  for (int v = 0; v < n; ++v)
    if (exterior[v] && !driven[v]) s.contactNodes.push_back(v);

  // Materials: Ogden per label.
  auto ogden = [&](double E, double nu) { return Material{Ogden::fromYoungPoisson(E, mo.alpha, nu)}; };
  std::vector<RegionMaterial> regions = {
      {kParenchyma, ogden(mo.parenchymaE, mo.poisson)},
      {kVentricles, ogden(mo.ventricleE, mo.ventriclePoisson)},
      {kTumour, ogden(mo.tumourE, mo.poisson)},
      {kBrainstem, ogden(mo.parenchymaE, mo.poisson)},
  };
  std::set<int> present(mesh.labels.data(), mesh.labels.data() + mesh.labels.size());
  regions.erase(std::remove_if(regions.begin(), regions.end(), [&](const RegionMaterial& m) { return !present.count(m.label); }),
                regions.end());
  FeModelOptions fo;
  fo.formulation = TetFormulation::NodalAveragedPressure;
  fo.threads = mo.threads;
  const FeModel model(mesh, regions, fo);

  DynamicRelaxationOptions dr;
  dr.tolerance = mo.toleranceMm;
  dr.maxIterations = mo.maxIterations;
  dr.verbose = mo.verbose;
  std::unique_ptr<RigidSurface> skull;
  if (mo.skullContact && !s.contactNodes.empty()) {
    skull = makeRigidSurface(splitNonManifold(exteriorSurface(mesh), &s.skullSplitEdges));
    dr.contact.surface = skull.get();
    dr.contact.nodes = s.contactNodes;
  }
  s.u = Eigen::Matrix3Xd::Zero(3, model.nodeCount());
  s.solve = solveDynamicRelaxation(model, bc, s.u, dr);
  s.solve.timings.insert(s.solve.timings.begin(), PhaseTime{"mesh", s.meshSeconds});
  return s;
}

}  // namespace brainshift
