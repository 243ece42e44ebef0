#include "pipeline/warp_job.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <set>

#include "core/error.h"
#include "image/image_io.h"
#include "mesh/mesh_io.h"
#include "mesh/rigid_surface_aabb.h"
#include "pipeline/label_roles.h"
#include "pipeline/output_names.h"
#include "warp/displacement_field_io.h"
#include "warp/vacated_gap.h"

namespace brainshift {

namespace fs = std::filesystem;

WarpResult warpStage(const TetMesh& mesh, const Eigen::Matrix3Xd& u, const ImageGeometry& grid,
                     const ScalarImage& image, const LabelImage* labels, Interpolation interpolation) {
  WarpResult w;
  std::vector<std::uint8_t> now, before;
  w.field = meshResamplingField(mesh, u, grid, {}, &w.report, &now);
  meshResamplingField(mesh, Eigen::Matrix3Xd::Zero(3, mesh.nodeCount()), grid, {}, nullptr, &before);
  std::vector<std::uint8_t> vacated(now.size(), 0);
  for (std::size_t v = 0; v < now.size(); ++v) vacated[v] = before[v] && !now[v];
  w.vacatedVoxels = fillVacatedGap(w.field, vacated, exteriorSurface(mesh));
  w.warped = resampleImage(image, w.field, interpolation);
  if (labels) w.warpedLabels = resampleLabels(*labels, w.field);
  return w;
}

std::vector<SegmentInfo> segmentInfos(const std::vector<Label>& values, const std::map<Label, std::string>& names) {
  static const std::array<unsigned char, 3> colours[] = {{128, 174, 128}, {216, 101, 79}, {230, 220, 70},
                                                          {183, 156, 220}, {111, 184, 210}, {241, 214, 145},
                                                          {177, 122, 101}};
  std::vector<SegmentInfo> out;
  for (Label l : values) {
    if (l == 0) continue;
    const auto it = names.find(l);
    out.push_back({l, it != names.end() ? it->second : "label" + std::to_string(l), colours[(l - 1) % 7]});
  }
  return out;
}

void writeWarpOutputs(const WarpResult& w, const std::vector<SegmentInfo>& segments, OutputStaging& staging) {
  // Files are named first (the staging list is not shared between threads); then the two
  // field files (HDF5 0.3 s, zlib NRRD 0.25 s on the default case) are written beside the
  // images. HDF5 is used by one thread only. On a throw, the futures wait for their threads.
  const fs::path t1 = staging.file(output_names::warpedT1);
  const bool labels = !w.warpedLabels.data.empty();
  const fs::path labelFile = labels ? staging.file(output_names::warpedLabels) : fs::path{};
  const fs::path segFile = labels ? staging.file(output_names::warpedSegmentation) : fs::path{};
  const fs::path h5 = staging.file(output_names::fieldH5), nrrd = staging.file(output_names::fieldNrrd);
  auto h5Write = std::async(std::launch::async, [&] { writeDisplacementFieldH5(w.field, h5); });
  auto nrrdWrite = std::async(std::launch::async, [&] { writeDisplacementFieldNrrd(w.field, nrrd); });
  writeScalarImage(w.warped, t1);
  if (labels) {
    writeLabelImage(w.warpedLabels, labelFile);
    writeSegmentation(w.warpedLabels, segments, segFile);
  }
  h5Write.get();
  nrrdWrite.get();
}

ImageGeometry meshBoxGrid(const TetMesh& mesh, const ImageGeometry& grid, int pad) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (Eigen::Index n = 0; n < mesh.X.cols(); ++n) {
    const Eigen::Vector3d ijk = grid.physicalToIndex(mesh.X.col(n));
    lo = lo.cwiseMin(ijk);
    hi = hi.cwiseMax(ijk);
  }
  ImageGeometry box = grid;
  Eigen::Vector3d first;
  for (int a = 0; a < 3; ++a) {  // clamped as doubles: a node far off the grid (or none) stays in range
    const double last = grid.size[a] - 1;
    const int i0 = static_cast<int>(std::clamp(std::floor(lo[a]) - pad, 0.0, last));
    const int i1 = static_cast<int>(std::clamp(std::ceil(hi[a]) + pad, 0.0, last));
    first[a] = i0;
    box.size[a] = std::max(1, i1 - i0 + 1);
  }
  box.origin = grid.indexToPhysical(first);
  return box;
}

void writeModelingField(const TetMesh& mesh, const Eigen::Matrix3Xd& u, const ImageGeometry& preopGrid,
                        const fs::path& h5, const fs::path& nrrd) {
  // On the mesh's box of the preop grid, two voxels wider: d = 0 on its rim, as outside it.
  const DisplacementImage field = meshModelingField(mesh, u, meshBoxGrid(mesh, preopGrid, 2));
  auto h5Write = std::async(std::launch::async, [&] { writeDisplacementFieldH5(field, h5, FieldDirection::Modeling); });
  writeDisplacementFieldNrrd(field, nrrd, FieldDirection::Modeling);
  h5Write.get();
}

std::vector<fs::path> runWarpJob(const WarpJobInputs& in, const fs::path& outDir) {
  MeshFields fields;
  const TetMesh mesh = readMeshVtu(in.mesh, &fields);
  const Eigen::MatrixXd& d = pointField(fields, "displacement", in.mesh.string());
  if (d.rows() != 3 || d.cols() != mesh.nodeCount())
    throw InputError(in.mesh.string() + ": 'displacement' must have 3 components per node");
  const Eigen::Matrix3Xd u = d;
  const ScalarImage image = readScalarImage(in.image);
  Segmentation preop;
  if (!in.labels.empty()) preop = readSegmentation(in.labels, rolePriority);
  const LabelImage& labels = preop.labels;
  const ImageGeometry grid = in.grid.empty() ? image.geometry : readScalarImage(in.grid).geometry;
  OutputStaging staging(outDir, {output_names::warp.begin(), output_names::warp.end()});  // before the warp
  const WarpResult w = warpStage(mesh, u, grid, image, in.labels.empty() ? nullptr : &labels, in.interpolation);
  std::set<Label> present(labels.data.begin(), labels.data.end());
  const std::map<Label, std::string> names =
      in.labels.empty() ? std::map<Label, std::string>{}
                        : labelNames(in.labelTable, preop.names, in.labels.string(), "--label-table");
  writeWarpOutputs(w, segmentInfos({present.begin(), present.end()}, names), staging);
  writeModelingField(mesh, u, image.geometry, staging.file(output_names::modelingH5),
                     staging.file(output_names::modelingNrrd));
  return staging.commit();
}

}  // namespace brainshift
