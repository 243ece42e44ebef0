#pragma once
// Loads from intraoperative evidence (DESIGN.md §2): where the exposed brain surface went,
// landmark pairs, or explicit node displacements, turned into prescribed nodal displacements
// of the preop mesh.
#include <Eigen/Core>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "core/image_grid.h"
#include "core/tet_mesh.h"

namespace brainshift {

/// Intraop evidence; any non-empty combination. Files are LPS unless they say otherwise.
struct IntraopEvidence {
  std::filesystem::path surface;            ///< exposed-cortex surface (.vtp/.vtk/.stl) inside the craniotomy
  std::filesystem::path preopLandmarks;     ///< landmarks in the preop image (.mrk.json/.fcsv)
  std::filesystem::path intraopLandmarks;   ///< the same landmarks intraoperatively (paired by label, else by order)
  std::filesystem::path nodeDisplacements;  ///< `id ux uy uz` lines for mesh nodes, mm
  std::filesystem::path brainLabelmap;      ///< intraop labelmap whose brain outline drives the nodes it left (the sunken cortex)

  bool empty() const {
    return surface.empty() && preopLandmarks.empty() && nodeDisplacements.empty() && brainLabelmap.empty();
  }
};

/// How exterior nodes are moved onto the intraop surface.
enum class SurfaceProjectionMode {
  MeanNormal,    ///< along the surface's mean normal (the direction the exposed cortex sank)
  ClosestPoint,  ///< to the closest surface point
};

struct EvidenceOptions {
  SurfaceProjectionMode projection = SurfaceProjectionMode::MeanNormal;  ///< node-to-surface correspondence
  double maxProjectionMm = 25.0;  ///< exterior nodes farther than this from the surface are not driven, mm
  double maxGrazingDeg = 60.0;    ///< MeanNormal: nodes whose outward normal is further than this from ±n̄ are not driven, degrees
  std::set<Label> brainLabels;    ///< brainLabelmap: labels that make up the brain (empty: the mesh's labels)
  double labelGapMm = 1.5;        ///< brainLabelmap: nodes farther than this from the intraop outline, and outside it, are driven, mm
  double labelSmoothingMm = 1.0;  ///< brainLabelmap: σ of the Gaussian smoothing before contouring the outline, mm
  double smoothingMm = 1.5;       ///< σ of the moving-least-squares smoothing of surface and labelmap displacements (movingLeastSquares), mm; 0: none
  double minDrivenJ = 0.2;        ///< tets of four driven nodes, or three with the fourth moved by their mean, keep J ≥ this, else their driven nodes are left undriven
};

/// Prescribed displacements from the evidence, one per driven node.
struct EvidenceLoads {
  std::vector<int> ids;               ///< driven mesh nodes (unique)
  Eigen::Matrix3Xd u;                 ///< 3×ids.size() displacements, LPS mm
  int surfaceNodes = 0;               ///< nodes driven by the surface
  int landmarkNodes = 0;              ///< nodes driven by landmark pairs
  int fileNodes = 0;                  ///< nodes driven by the node-displacement file
  int labelmapNodes = 0;              ///< nodes driven by the intraop brain labelmap
  std::vector<std::string> summary;   ///< one line per evidence: file and nodes driven
};

/// Resolves the evidence on the preop mesh:
/// - surface: exterior nodes (facets with outside label 0) whose line along the surface's
///   area-weighted mean normal n̄ meets the surface within maxProjectionMm move to that
///   intersection (MeanNormal); nodes whose line misses it lie outside the craniotomy and
///   are not driven, nor are nodes whose outward normal is more than maxGrazingDeg from ±n̄
///   (the line grazes the surface there). n̄ is the direction the exposed cortex sank as a whole; moving along it
///   keeps neighbouring nodes from crossing over the gyri, which closest-point projection
///   does once the shift exceeds the sulcal depth (ClosestPoint: to the closest point, when
///   that point is not on the surface's rim).
/// - brain labelmap: its brain outline (labelSurface) is where the brain surface went.
///   Exterior nodes that now lie outside the intraop brain (their voxel is not brain) and
///   more than labelGapMm from the outline — the cortex sank away from them — move to the
///   closest outline point; the rest stay with the skull contact. Nodes whose closest point
///   is on the outline's rim (the labelmap's field-of-view edge) are not driven.
/// - surface and labelmap displacements are smoothed over the driven nodes by moving least
///   squares with σ = smoothingMm (movingLeastSquares: affine fields kept exactly), so that
///   the surface's faceting does not enter a fine mesh as strain.
/// - landmark pairs: the mesh vertex nearest to each preop landmark (which must lie inside
///   the mesh) gets the landmark's displacement, overriding a surface value there.
/// - node file: displacements as given (override both).
/// Then every tet whose four nodes are all driven and which the evidence would squash below
/// J = minDrivenJ (it cannot adapt), or of three driven nodes that would with the fourth
/// moved by their mean, has its driven nodes' prescriptions dropped (contact takes over).
/// Throws InputError naming the file: a surface that drives no node (does not touch the
/// brain), a landmark outside the mesh, unpaired landmark lists, two landmarks on one node.
EvidenceLoads evidenceLoads(const IntraopEvidence& evidence, const TetMesh& mesh, const EvidenceOptions& options = {});

/// Before meshing, from the files alone: the evidence surface's points and the preop
/// landmarks must come within options.maxProjectionMm of the box of the brain's voxels
/// (labels `brainLabels` of `labels`), or no node could be driven by them. Throws InputError
/// naming the evidence file and `labelsSource` with the distance: a file of another case or
/// frame, or a RAS file read as LPS, is refused in a second instead of after meshing.
void requireEvidenceNearBrain(const IntraopEvidence& evidence, const LabelImage& labels,
                              const std::vector<Label>& brainLabels, const std::string& labelsSource,
                              const EvidenceOptions& options = {});

}  // namespace brainshift
