#pragma once
// RigidSurface over a closed triangle surface, backed by a CGAL AABB tree.
#include <memory>

#include "core/rigid_surface.h"
#include "core/tet_mesh.h"
#include "mesh/surface_io.h"

namespace brainshift {

/// Builds the closest-point structure. The surface must be closed, manifold and
/// consistently oriented (it is flipped if its normals point inward).
/// Throws InputError otherwise.
std::unique_ptr<RigidSurface> makeRigidSurface(const TriangleSurface& surface);

/// The exterior boundary of a tet mesh (facets with outside label 0) as a triangle surface,
/// outward oriented: the preop brain outline, used as the rigid skull.
TriangleSurface exteriorSurface(const TetMesh& mesh);

}  // namespace brainshift
