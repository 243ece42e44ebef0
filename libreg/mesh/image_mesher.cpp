// The only translation unit that includes CGAL Mesh_3 (slow to compile: keep it alone).
#include "mesh/image_mesher.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Image_3.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_3/generate_label_weights.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_constant_domain_field_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>

#include <algorithm>
#include <cstring>
#include <set>
#include <string>
#include <unordered_map>

#include "core/error.h"

namespace brainshift {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;
using SizingField = CGAL::Mesh_constant_domain_field_3<Domain::R, Domain::Index>;

// CGAL image in "scaled index space": point = spacing ⊙ index (no origin, no rotation).
// Meshing there and mapping nodes through origin + direction · p afterwards keeps every
// angle (direction is orthonormal) and supports any direction matrix.
CGAL::Image_3 toCgalImage(const LabelImage& img, const std::set<Label>& keep) {
  const auto& g = img.geometry;
  _image* im = _createImage(g.size[0], g.size[1], g.size[2], 1, g.spacing[0], g.spacing[1],
                            g.spacing[2], sizeof(Label), WK_FIXED, SGN_UNSIGNED);
  auto* dst = static_cast<Label*>(im->data);
  for (std::size_t v = 0; v < img.data.size(); ++v)
    dst[v] = keep.count(img.data[v]) ? img.data[v] : Label{0};
  return CGAL::Image_3(im);
}

}  // namespace

TetMesh meshLabelImage(const LabelImage& labels, const ImageMeshOptions& opt) {
  const auto& g = labels.geometry;
  if (labels.data.empty() || labels.data.size() != g.voxelCount())
    throw InputError("labelmap is empty or its size does not match its geometry");
  std::set<Label> present(labels.data.begin(), labels.data.end());
  present.erase(0);
  std::set<Label> keep;
  if (opt.labels.empty()) {
    keep = present;
  } else {
    for (Label l : opt.labels) {
      if (!present.count(l))
        throw InputError("--labels: label " + std::to_string(l) + " is not present in the labelmap");
      keep.insert(l);
    }
  }
  if (keep.empty()) throw InputError("labelmap has no non-zero label to mesh");
  for (const auto& [l, s] : opt.labelSizeMm) {
    if (!keep.count(l))
      throw InputError("--label-size: label " + std::to_string(l) + " is not among the meshed labels");
    if (!(s > 0)) throw InputError("--label-size: size for label " + std::to_string(l) + " must be > 0");
  }
  if (!(opt.sizeMm > 0)) throw InputError("--size-mm must be > 0");
  if (!(opt.facetDistanceMm > 0)) throw InputError("--facet-distance-mm must be > 0");

  const CGAL::Image_3 image = toCgalImage(labels, keep);
  CGAL::Random rng(0);  // fixed seed: the same input gives the same mesh
  const double sigma = g.spacing.maxCoeff();
  const CGAL::Image_3 weights = opt.smoothLabels
                                    ? CGAL::Mesh_3::generate_label_weights(image, sigma)
                                    : CGAL::Image_3();
  namespace P = CGAL::parameters;
  const Domain domain =
      opt.smoothLabels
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
  const Criteria criteria(P::facet_angle = opt.facetAngleDeg, P::facet_size = facetSize,
                          P::facet_distance = opt.facetDistanceMm,
                          P::cell_radius_edge_ratio = opt.cellRadiusEdgeRatio,
                          P::cell_size = cellSize);

  CGAL::get_default_random() = CGAL::Random(0);
  const C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(
      domain, criteria,
      opt.lloyd ? P::lloyd() : P::no_lloyd(), opt.odt ? P::odt() : P::no_odt(),
      opt.perturb ? P::perturb(P::sliver_bound = opt.sliverBoundDeg) : P::no_perturb(),
      opt.exude ? P::exude(P::sliver_bound = opt.sliverBoundDeg) : P::no_exude());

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
        pts.push_back(g.origin + g.direction * Eigen::Vector3d(p.x(), p.y(), p.z()));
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
  computeBoundaryFacets(mesh);
  return mesh;
}

}  // namespace brainshift
