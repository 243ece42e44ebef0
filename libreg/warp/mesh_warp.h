#pragma once
// Dense resampling field from a solved mesh: the exact inverse of the piecewise-linear map
// φ(X) = X + u(X), found by locating each voxel in the *deformed* mesh.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/image_grid.h"
#include "core/tet_mesh.h"

namespace brainshift {

/// What the field holds at voxels that no deformed tet covers.
/// Zero is the physically right value for brain shift: the mesh is the brain (and what
/// moves with it), everything outside it — CSF rim, skull, scalp, air — is rigidly attached
/// to the head and does not move between the preop and intraop images, so those voxels
/// resample from where they are. (A gap can open between the deformed brain surface and the
/// skull, e.g. under a craniotomy; it too resamples in place, so a transform applied to the
/// preop image shows preop brain there. warpStage (pipeline/warp_job.h) marks those voxels
/// as vacated in the warped image and labels it writes.)
enum class OutsideMesh {
  Zero,  ///< d = 0: tissue outside the model (skull, scalp) does not move
};

struct MeshWarpOptions {
  double barycentricTolerance = 1e-9;  ///< a voxel is inside a tet when every barycentric ≥ −tolerance
  OutsideMesh outside = OutsideMesh::Zero;  ///< field value where the deformed mesh does not reach
};

struct MeshWarpReport {
  std::size_t insideVoxels = 0;   ///< voxels covered by the deformed mesh
  std::size_t outsideVoxels = 0;  ///< voxels given the OutsideMesh value
  int invertedTets = 0;           ///< deformed tets with J ≤ 0 (skipped; the map is not invertible there)
  double seconds = 0;             ///< wall time
};

/// Resampling field on `grid` (ITK convention): for a voxel centre x inside the deformed
/// tet t = φ(T), d(x) = φ⁻¹(x) − x with φ⁻¹(x) = Σ_a b_a X_a, where b are the barycentric
/// coordinates of x in the deformed nodes x_a = X_a + u_a. So x + d(x) is the preop point
/// that moved to x. u: 3×nodeCount, mm (only the 4 corner nodes of each tet are used).
/// Equivalently d(x) = −Σ b_a u_a. Where φ is affine (e.g. a rigid motion) the field is
/// exact; elsewhere it is the exact inverse of the piecewise-linear FE map.
///
/// Algorithm: each deformed tet with J > 0 is rasterised over the voxel centres of its
/// bounding box, barycentrics from the precomputed inverse of its deformed edge matrix in
/// index space; the voxels of each k-plane are filled by one thread visiting the tets in
/// id order, so a voxel on a shared face (or inside overlapping tets) belongs to the lowest
/// tet id containing it: race-free, and the same field for any number of OpenMP threads.
/// Tets with J ≤ 0 are skipped and counted (report->invertedTets); the voxels only they
/// cover get the OutsideMesh value. `covered`, when given, receives one byte per voxel: 1
/// where a deformed tet covers it. Throws InputError when u does not have one column per node.
DisplacementImage meshResamplingField(const TetMesh& mesh, const Eigen::Matrix3Xd& u, const ImageGeometry& grid,
                                      const MeshWarpOptions& options = {}, MeshWarpReport* report = nullptr,
                                      std::vector<std::uint8_t>* covered = nullptr);

/// Modelling field on `grid` (the direction points move, Slicer's "to parent"): for a voxel
/// centre X inside the undeformed tet T, d(X) = Σ_a b_a u_a, b the barycentric coordinates
/// of X in T — the FE displacement itself, exact, no inversion. So X + d(X) is where the
/// preop point X went; d = 0 outside the mesh. (It is meshResamplingField of the deformed
/// mesh moved back by −u, whose inverse map is X ↦ X + u(X).)
DisplacementImage meshModelingField(const TetMesh& mesh, const Eigen::Matrix3Xd& u, const ImageGeometry& grid,
                                    MeshWarpReport* report = nullptr);

}  // namespace brainshift
