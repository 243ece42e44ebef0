#include "pipeline/warp_job.h"

#include <set>

#include "core/error.h"
#include "image/image_io.h"
#include "mesh/mesh_io.h"
#include "warp/displacement_field_io.h"

namespace brainshift {

namespace fs = std::filesystem;

WarpResult warpStage(const TetMesh& mesh, const Eigen::Matrix3Xd& u, const ImageGeometry& grid,
                     const ScalarImage& image, const LabelImage* labels, Interpolation interpolation,
                     float vacatedValue) {
  WarpResult w;
  std::vector<std::uint8_t> now, before;
  w.field = meshResamplingField(mesh, u, grid, {}, &w.report, &now);
  meshResamplingField(mesh, Eigen::Matrix3Xd::Zero(3, mesh.nodeCount()), grid, {}, nullptr, &before);
  w.warped = resampleImage(image, w.field, interpolation);
  if (labels) w.warpedLabels = resampleLabels(*labels, w.field);
  for (std::size_t v = 0; v < now.size(); ++v) {
    if (now[v] || !before[v]) continue;
    ++w.vacatedVoxels;
    w.warped.data[v] = vacatedValue;
    if (labels) w.warpedLabels.data[v] = 0;
  }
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
  writeScalarImage(w.warped, staging.file("warped_t1.nrrd"));
  if (!w.warpedLabels.data.empty()) {
    writeLabelImage(w.warpedLabels, staging.file("warped_labels.nrrd"));
    writeSegmentation(w.warpedLabels, segments, staging.file("warped_labels.seg.nrrd"));
  }
  writeDisplacementFieldH5(w.field, staging.file("displacement_field.h5"));
  writeDisplacementFieldNrrd(w.field, staging.file("displacement_field.nrrd"));
}

std::vector<fs::path> runWarpJob(const WarpJobInputs& in, const fs::path& outDir) {
  MeshFields fields;
  const TetMesh mesh = readMeshVtu(in.mesh, &fields);
  const Eigen::MatrixXd& d = pointField(fields, "displacement", in.mesh.string());
  if (d.rows() != 3 || d.cols() != mesh.nodeCount())
    throw InputError(in.mesh.string() + ": 'displacement' must have 3 components per node");
  const Eigen::Matrix3Xd u = d;
  const ScalarImage image = readScalarImage(in.image);
  LabelImage labels;
  if (!in.labels.empty()) labels = readLabelImage(in.labels);
  const ImageGeometry grid = in.grid.empty() ? image.geometry : readScalarImage(in.grid).geometry;
  const WarpResult w = warpStage(mesh, u, grid, image, in.labels.empty() ? nullptr : &labels, in.interpolation);
  std::set<Label> present(labels.data.begin(), labels.data.end());
  OutputStaging staging(outDir);
  writeWarpOutputs(w, segmentInfos({present.begin(), present.end()}, {{1, "parenchyma"}, {2, "ventricles"},
                                                                      {3, "tumour"}, {4, "brainstem"}}),
                   staging);
  return staging.commit();
}

}  // namespace brainshift
