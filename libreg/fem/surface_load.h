#pragma once
// Consistent nodal loads of surface tractions and pressures on boundary facets (dead loads:
// reference geometry and normals), for linear and quadratic models.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "core/tet_mesh.h"
#include "fem/fe_model.h"

namespace brainshift {

/// f_a = ∫ N_a t(X) dA over the facets of `mesh` (its boundary/interface triangles,
/// mesh.facets) listed in `facets`, with a degree-4 triangle rule and the shape functions
/// of the element owning each facet. Returns 3×model.nodeCount() loads, µN
/// (t in Pa = µN/mm², areas in mm²). Throws InputError for a facet id out of range or a
/// facet that is not a face of any tet.
Eigen::Matrix3Xd surfaceTractionLoad(const FeModel& model, const TetMesh& mesh, const std::vector<int>& facets,
                                     const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& traction);

/// Uniform pressure p (Pa, positive pushes into the body) on facets: t = −p n with n the
/// facet's reference normal (mesh.facets point out of their owning tet).
Eigen::Matrix3Xd pressureLoad(const FeModel& model, const TetMesh& mesh, const std::vector<int>& facets, double p);

}  // namespace brainshift
