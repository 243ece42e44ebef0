// The only translation unit that includes CGAL Mesh_3 (slow to compile: keep it alone).
#include "mesh/image_mesher.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Image_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_3/generate_label_weights.h>
#include <CGAL/Mesh_3/initialize_triangulation_from_labeled_image.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_constant_domain_field_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/refine_mesh_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <sstream>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "core/image_geometry_check.h"
#include "core/stopwatch.h"
#include "mesh/tet_count_estimate.h"

namespace brainshift {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;
using SizingField = CGAL::Mesh_constant_domain_field_3<Domain::R, Domain::Index>;

// Per-label sizes, capped inside refinement balls (ball centres in CGAL's scaled index space).
struct LocalSizing {
  using FT = K::FT;  // MeshDomainField_3
  using Point_3 = K::Point_3;
  using Index = Domain::Index;
  const SizingField* base;
  std::vector<std::array<double, 5>> balls;  // centre x, y, z, radius², size
  K::FT operator()(const K::Point_3& p, int dim, const Domain::Index& index) const {
    double s = (*base)(p, dim, index);
    for (const auto& b : balls) {
      const double dx = p.x() - b[0], dy = p.y() - b[1], dz = p.z() - b[2];
      if (dx * dx + dy * dy + dz * dz <= b[3]) s = std::min(s, b[4]);
    }
    return s;
  }
};

// CGAL image in "scaled index space" of the bounding box of the kept labels (plus a
// margin): point = spacing ⊙ (index − lo). Meshing there and mapping nodes through
// origin + direction · (spacing ⊙ lo + p) afterwards keeps every angle (direction is
// orthonormal), supports any direction matrix, and skips the empty part of the field of view.
struct CroppedImage {
  CGAL::Image_3 image;
  Eigen::Vector3d offsetMm;  // spacing ⊙ lo
};

CroppedImage toCgalImage(const LabelImage& img, const std::set<Label>& keepSet, int margin) {
  const auto& g = img.geometry;
  std::vector<std::uint8_t> keep(std::size_t{1} << 16, 0);  // per-voxel lookups: a flat table, not the set
  for (Label l : keepSet) keep[l] = 1;
  std::array<int, 3> lo = g.size, hi{-1, -1, -1};
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        if (keep[img.data[g.linear(i, j, k)]]) {
          const int ijk[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], ijk[a]), hi[a] = std::max(hi[a], ijk[a]);
        }
  std::array<int, 3> n;
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, lo[a] - margin);
    hi[a] = std::min(g.size[a] - 1, hi[a] + margin);
    n[a] = hi[a] - lo[a] + 1;
  }
  _image* im = _createImage(n[0], n[1], n[2], 1, g.spacing[0], g.spacing[1], g.spacing[2],
                            sizeof(Label), WK_FIXED, SGN_UNSIGNED);
  auto* dst = static_cast<Label*>(im->data);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const Label v = img.data[g.linear(i + lo[0], j + lo[1], k + lo[2])];
        *dst++ = keep[v] ? v : Label{0};
      }
  return {CGAL::Image_3(im), g.spacing.cwiseProduct(Eigen::Vector3d(lo[0], lo[1], lo[2]))};
}

// Throws InputError naming the size that contributes most when the predicted tet count
// exceeds opt.maxPredictedTets.
void refuseHugeMeshes(const LabelImage& labels, const std::set<Label>& keep, const ImageMeshOptions& opt) {
  const TetCountEstimate e = estimateTetCount(labels, keep, opt);
  if (!(e.tets > opt.maxPredictedTets)) return;
  std::string culprit;
  if (e.largestPartIsBall) culprit = opt.names.refine + " (a refinement ball's size_mm)";
  else if (opt.labelSizeMm.count(e.largestPartLabel)) culprit = opt.names.labelSize + " (label " + std::to_string(e.largestPartLabel) + ")";
  else culprit = opt.names.size;
  std::ostringstream m;
  m.precision(3);
  m << culprit << ": cell size " << e.largestPartSizeMm << " mm predicts about " << e.tets
    << " tets, above the limit of " << opt.maxPredictedTets << ": use a larger size (or raise the limit with "
    << opt.names.maxTets << " if this machine has the memory and time)";
  throw InputError(m.str());
}

}  // namespace

TetMesh meshLabelImage(const LabelImage& labels, const ImageMeshOptions& opt,
                       ImageMeshTimings* timings) {
  const auto t0 = Clock::now();
  ImageMeshTimings tm;
  const auto& g = labels.geometry;
  if (labels.data.empty() || labels.data.size() != g.voxelCount())
    throw InputError("labelmap is empty or its size does not match its geometry");
  requireUsableGeometry(g, "labelmap");  // CGAL's image wrapper crashes on a zero spacing
  std::vector<std::uint8_t> seen(std::size_t{1} << 16, 0);  // Label is 16-bit: flat, not a set insert per voxel
  for (Label v : labels.data) seen[v] = 1;
  std::set<Label> present;
  for (std::size_t l = 1; l < seen.size(); ++l)
    if (seen[l]) present.insert(static_cast<Label>(l));
  std::set<Label> keep;
  if (opt.labels.empty()) {
    keep = present;
  } else {
    for (Label l : opt.labels) {
      if (!present.count(l))
        throw InputError(opt.names.labels + ": label " + std::to_string(l) + " is not present in the labelmap");
      keep.insert(l);
    }
  }
  if (keep.empty()) throw InputError("labelmap has no non-zero label to mesh");
  for (const auto& [l, s] : opt.labelSizeMm) {
    if (!keep.count(l))
      throw InputError(opt.names.labelSize + ": label " + std::to_string(l) + " is not among the meshed labels");
    if (!(s > 0) || !std::isfinite(s))
      throw InputError(opt.names.labelSize + ": size for label " + std::to_string(l) + " must be > 0");
  }
  if (!(opt.sizeMm > 0) || !std::isfinite(opt.sizeMm)) throw InputError(opt.names.size + " must be > 0");
  for (const auto& b : opt.refine)
    if (!(b.radiusMm > 0) || !(b.sizeMm > 0) || !b.centreMm.allFinite() || !std::isfinite(b.radiusMm) ||
        !std::isfinite(b.sizeMm))
      throw InputError(opt.names.refine + ": a refinement ball needs a finite centre, radius_mm > 0 and size_mm > 0");
  refuseHugeMeshes(labels, keep, opt);
  // Surface accuracy scales with the element size: a fixed small distance on a coarse mesh
  // forces tiny surface facets under big cells, and the sliver optimiser then stalls.
  double smallest = opt.sizeMm;
  for (const auto& [l, s] : opt.labelSizeMm) smallest = std::min(smallest, s);
  // (Not the refinement balls' sizes: a global facet distance that small would refine everywhere.)
  const double facetDistance = opt.facetDistanceMm > 0 ? opt.facetDistanceMm : 0.15 * smallest;

  const CroppedImage cropped = toCgalImage(labels, keep, 4);
  const CGAL::Image_3& image = cropped.image;
  CGAL::Random rng(0);  // fixed seed: the same input gives the same mesh
  auto clock = Clock::now();
  const bool smooth = opt.labelSmoothingMm > 0;
  const CGAL::Image_3 weights = smooth
                                    ? CGAL::Mesh_3::generate_label_weights(image, opt.labelSmoothingMm)
                                    : CGAL::Image_3();
  tm.weights = secondsSince(clock);
  namespace P = CGAL::parameters;
  const Domain domain =
      smooth
          ? Domain::create_labeled_image_mesh_domain(image, P::weights = weights,
                                                     P::relative_error_bound = 1e-6,
                                                     P::p_rng = &rng)
          : Domain::create_labeled_image_mesh_domain(image, P::relative_error_bound = 1e-6,
                                                     P::p_rng = &rng);

  // Per-label sizes: cells of that subdomain, and the surface patches bounding it.
  SizingField cellSize(opt.sizeMm), facetSize(opt.sizeMm);
  std::vector<int> all(keep.begin(), keep.end());
  all.push_back(0);
  for (const auto& [l, s] : opt.labelSizeMm) {
    cellSize.set_size(s, 3, domain.index_from_subdomain_index(l));
    for (int other : all) {
      if (other == l) continue;
      const double fs = std::min(s, opt.labelSizeMm.count(other) ? opt.labelSizeMm.at(other) : s);
      for (auto patch : {std::make_pair(int(l), other), std::make_pair(other, int(l))})
        facetSize.set_size(fs, 2, domain.index_from_surface_patch_index(patch));
    }
  }
  LocalSizing cellSizing{&cellSize, {}}, facetSizing{&facetSize, {}};
  for (const auto& b : opt.refine) {
    // LPS → scaled index space of the cropped image: p = Dᵀ(x − origin) − offset.
    const Eigen::Vector3d c = labels.geometry.direction.transpose() * (b.centreMm - labels.geometry.origin) - cropped.offsetMm;
    const std::array<double, 5> ball{c.x(), c.y(), c.z(), b.radiusMm * b.radiusMm, b.sizeMm};
    cellSizing.balls.push_back(ball);
    facetSizing.balls.push_back(ball);
  }
  const Criteria criteria(P::facet_angle = opt.facetAngleDeg, P::facet_size = facetSizing,
                          P::facet_distance = facetDistance,
                          P::cell_radius_edge_ratio = opt.cellRadiusEdgeRatio,
                          P::cell_size = cellSizing);

  CGAL::get_default_random() = CGAL::Random(0);
  clock = Clock::now();
  // Seed every connected component of every label (CGAL's default initial points come
  // from random rays and can miss a whole component, e.g. one lateral ventricle).
  C3t3 c3t3;
  {
    std::ostringstream chatter;  // CGAL reports its progress on std::cout: keep stdout ours
    std::streambuf* saved = std::cout.rdbuf(chatter.rdbuf());
    try {
      ::initialize_triangulation_from_labeled_image(c3t3, domain, image, criteria, Label{0});
    } catch (...) {
      std::cout.rdbuf(saved);
      throw;
    }
    std::cout.rdbuf(saved);
  }
  CGAL::refine_mesh_3(c3t3, domain, criteria, P::no_lloyd(), P::no_odt(), P::no_perturb(),
                      P::no_exude());
  tm.refine = secondsSince(clock);
  clock = Clock::now();
  if (opt.lloyd) CGAL::lloyd_optimize_mesh_3(c3t3, domain, P::time_limit = 0);
  if (opt.odt) CGAL::odt_optimize_mesh_3(c3t3, domain, P::time_limit = 0);
  // sliverBoundDeg defaults to 7° rather than 10°: perturbation keeps trying until it gives
  // up where the bound is out of reach, as 10° can be at registration mesh sizes, so the
  // higher target costs optimisation time without better registration (docs/benchmarks.md,
  // "Meshing").
  if (opt.perturb) CGAL::perturb_mesh_3(c3t3, domain, P::sliver_bound = opt.sliverBoundDeg);
  if (opt.exude) CGAL::exude_mesh_3(c3t3, P::sliver_bound = opt.sliverBoundDeg);
  tm.optimise = secondsSince(clock);

  // Export the cells of the complex and the vertices they use.
  const Tr& tr = c3t3.triangulation();
  std::unordered_map<Tr::Vertex_handle, int> id;
  std::vector<Eigen::Vector3d> pts;
  TetMesh mesh;
  mesh.tets.resize(4, static_cast<Eigen::Index>(c3t3.number_of_cells_in_complex()));
  mesh.labels.resize(mesh.tets.cols());
  Eigen::Index t = 0;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c, ++t) {
    for (int a = 0; a < 4; ++a) {
      const auto vh = c->vertex(a);
      auto [it, inserted] = id.emplace(vh, static_cast<int>(pts.size()));
      if (inserted) {
        const auto& p = tr.point(vh).point();
        pts.push_back(g.origin + g.direction * (cropped.offsetMm + Eigen::Vector3d(p.x(), p.y(), p.z())));
      }
      mesh.tets(a, t) = it->second;
    }
    mesh.labels[t] = static_cast<int>(c3t3.subdomain_index(c));
  }
  mesh.X.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) mesh.X.col(static_cast<Eigen::Index>(i)) = pts[i];
  // A direction matrix with det < 0 mirrors space: restore positive orientation.
  for (Eigen::Index c = 0; c < mesh.tets.cols(); ++c)
    if (tetVolume(mesh, static_cast<int>(c)) < 0) std::swap(mesh.tets(2, c), mesh.tets(3, c));
  sortNodesSpatially(mesh);
  computeBoundaryFacets(mesh);
  tm.total = secondsSince(t0);
  if (timings) *timings = tm;
  return mesh;
}

}  // namespace brainshift
