#include "pipeline/report_job.h"

#include <set>

#include "core/error.h"
#include "image/image_io.h"
#include "image/segmentation_io.h"
#include "pipeline/label_roles.h"
#include "pipeline/output_names.h"
#include "pipeline/output_staging.h"
#include "report/landmark_error.h"
#include "report/markups_io.h"
#include "report/report_tables.h"
#include "report/structure_report.h"
#include "warp/displacement_field_io.h"

namespace brainshift {

namespace fs = std::filesystem;

std::vector<fs::path> runReportJob(const ReportJobInputs& in, const std::map<Label, std::string>& names,
                                   const fs::path& outDir) {
  // A layered preop .seg.nrrd flattened as register flattens it, so its values match the warped labels'.
  const LabelImage preop = readSegmentation(in.preopLabels, rolePriority).labels, warped = readLabelImage(in.warpedLabels);
  LabelImage intraop;
  if (!in.intraopLabels.empty()) intraop = readLabelImage(in.intraopLabels);
  if (in.preopLandmarks.empty() != in.intraopLandmarks.empty())
    throw InputError("landmarks: both the preop and the intraop landmark files are needed (got only " +
                     (in.preopLandmarks.empty() ? in.intraopLandmarks : in.preopLandmarks).string() + ")");
  if (!in.preopLandmarks.empty() && in.field.empty())
    throw InputError(in.preopLandmarks.string() + ": landmarks need the displacement field (--field)");
  OutputStaging staging(outDir, {output_names::report.begin(), output_names::report.end()});
  RegistrationReport rep;
  rep.caseName = "report of " + in.warpedLabels.filename().string();
  std::vector<StructureSpec> specs;
  for (Label l : std::set<Label>(preop.data.begin(), preop.data.end()))
    if (l != 0) {
      const auto it = names.find(l);
      specs.push_back({l, it != names.end() ? it->second : "label" + std::to_string(l)});
    }
  rep.structures = structureReports(preop, warped, in.intraopLabels.empty() ? nullptr : &intraop, specs);
  if (!in.field.empty()) {
    FieldDirection direction;
    const DisplacementImage field = readDisplacementField(in.field, &direction);
    // Landmark errors pull intraop points back through x + d(x): a modelling field would
    // move them the other way.
    if (direction != FieldDirection::Resampling)
      throw InputError("--field " + in.field.string() +
                       ": a modelling field (points' direction); give the resampling field, register's displacement_field.h5");
    double maxD = 0, sum = 0;
    for (const auto& d : field.data) {
      maxD = std::max(maxD, static_cast<double>(d.norm()));
      sum += d.norm();
    }
    rep.maxDisplacementMm = maxD;  // of the field's voxels here (register reports nodal values)
    rep.meanDisplacementMm = field.data.empty() ? 0 : sum / field.data.size();
    if (!in.preopLandmarks.empty())
      rep.landmarks = landmarkErrors(readPointList(in.preopLandmarks), readPointList(in.intraopLandmarks), field,
                                     in.preopLandmarks.string(), in.intraopLandmarks.string());
    rep.notes.push_back("displacement statistics over the voxels of " + in.field.filename().string());
  }
  const ReportFiles rf = writeReport(rep, staging.directory(), "report");
  for (const auto& f : rf.files) staging.adopt(f.filename().string());
  return staging.commit();
}

}  // namespace brainshift
