#pragma once
// Tetrahedral meshes as VTK XML files that Slicer opens in place (FieldData SPACE = LPS).
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "core/tet_mesh.h"

namespace brainshift {

/// A named data array: components × (nodes or tets).
struct MeshField {
  std::string name;          ///< array name in the file
  Eigen::MatrixXd values;    ///< components × count
};

/// Extra arrays written beside the mesh.
struct MeshFields {
  std::vector<MeshField> point;  ///< one column per node
  std::vector<MeshField> cell;   ///< one column per tet
};

/// Writes `.vtu` (tets, cell data "label", plus `fields`), atomically. Throws OutputError.
void writeMeshVtu(const TetMesh& mesh, const std::filesystem::path& path,
                  const MeshFields& fields = {});

/// Writes the boundary/interface facets as `.vtp` with cell data "labels" (inside, outside).
void writeFacetsVtp(const TetMesh& mesh, const std::filesystem::path& path);

/// Reads a `.vtu` of linear tets with cell data "label" (missing: every tet label 1).
/// Points in a file whose SPACE is RAS are converted to LPS (and so are 3-component point
/// arrays, e.g. displacement). Facets are recomputed. With `fields`, every numeric point and
/// cell array is returned too. Throws InputError naming the file on a missing/corrupt file
/// or non-tet cells.
TetMesh readMeshVtu(const std::filesystem::path& path, MeshFields* fields = nullptr);

/// The point array `name` of `fields` (components × nodes). Throws InputError naming `source`.
const Eigen::MatrixXd& pointField(const MeshFields& fields, const std::string& name, const std::string& source);

}  // namespace brainshift
