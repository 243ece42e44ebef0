#pragma once
// Makes a closed, outward-oriented triangle surface with non-manifold edges and vertices
// (two parts of a solid touching along an edge or at a vertex, as CGAL's mesh of a
// sulcus or the interhemispheric fissure can produce) combinatorially manifold, so that
// makeRigidSurface accepts it. Geometry is unchanged: only vertices are duplicated.
#include "mesh/surface_io.h"

namespace brainshift {

/// At an edge used by 2k > 2 triangles, the triangles are sorted by angle about the edge
/// and each one is glued to its angular neighbour on the side of the solid (the wedge its
/// outward normal points away from), so the solid's two parts meet along two separate
/// copies of the edge. Then every vertex gets one copy per fan of triangles connected
/// through its glued edges. `splitEdges` / `splitVertices` receive the counts (may be null).
TriangleSurface splitNonManifold(const TriangleSurface& surface, int* splitEdges = nullptr,
                                 int* splitVertices = nullptr);

}  // namespace brainshift
