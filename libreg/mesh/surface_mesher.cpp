#include "mesh/surface_mesher.h"

#include <tetgen.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.h"

namespace brainshift {

TetMesh meshSurfaceFile(const std::filesystem::path& path, const SurfaceMeshOptions& opt) {
  if (!(opt.sizeMm > 0)) throw InputError("--size-mm must be > 0");
  const TriangleSurface surf = readSurface(path, opt.space);
  if (const int open = countNonManifoldEdges(surf))
    throw InputError("surface is not closed (" + std::to_string(open) + " open or non-manifold edges): " +
                     path.string());

  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(surf.V.cols());
  in.pointlist = new REAL[3 * in.numberofpoints];
  std::copy(surf.V.data(), surf.V.data() + 3 * in.numberofpoints, in.pointlist);
  in.numberoffacets = static_cast<int>(surf.F.cols());
  in.facetlist = new tetgenio::facet[in.numberoffacets];
  in.facetmarkerlist = nullptr;
  for (int f = 0; f < in.numberoffacets; ++f) {
    tetgenio::facet& fc = in.facetlist[f];
    tetgenio::init(&fc);
    fc.numberofpolygons = 1;
    fc.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&fc.polygonlist[0]);
    fc.polygonlist[0].numberofvertices = 3;
    fc.polygonlist[0].vertexlist = new int[3];
    for (int c = 0; c < 3; ++c) fc.polygonlist[0].vertexlist[c] = surf.F(c, f);
  }
  // p: PLC, q: quality (radius-edge/min dihedral), a: max volume, Q: quiet, z: 0-based.
  const double maxVol = std::pow(opt.sizeMm, 3) / (6.0 * std::sqrt(2.0));
  char sw[128];
  std::snprintf(sw, sizeof sw, "pq%.3f/%.3fa%.6fQz", opt.radiusEdgeRatio, opt.minDihedralDeg, maxVol);
  try {
    tetrahedralize(sw, &in, &out);
  } catch (...) {
    throw InputError("TetGen failed on surface (self-intersecting or degenerate?): " + path.string());
  }
  if (out.numberoftetrahedra == 0) throw InputError("TetGen produced no tetrahedra from " + path.string());

  TetMesh mesh;
  mesh.X = Eigen::Map<Eigen::Matrix3Xd>(out.pointlist, 3, out.numberofpoints);
  mesh.tets = Eigen::Map<Eigen::Matrix4Xi>(out.tetrahedronlist, 4, out.numberoftetrahedra);
  mesh.labels.setConstant(out.numberoftetrahedra, opt.label);
  for (Eigen::Index c = 0; c < mesh.tets.cols(); ++c)
    if (tetVolume(mesh, static_cast<int>(c)) < 0) std::swap(mesh.tets(2, c), mesh.tets(3, c));
  sortNodesSpatially(mesh);
  computeBoundaryFacets(mesh);
  return mesh;
}

}  // namespace brainshift
