// `brainshift warp` and `brainshift report`: register's warp and report stages alone, from
// files (e.g. to re-warp another image with a solved mesh, or to re-score a warp).
#include <iostream>

#include "commands.h"
#include "image/segmentation_io.h"
#include "pipeline/label_roles.h"
#include "pipeline/report_job.h"
#include "pipeline/warp_job.h"

namespace brainshift::cli {

void addWarpCommand(CLI::App& app) {
  struct Args {
    WarpJobInputs in;
    std::string out, interpolation = "linear";
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("warp", "Warp stage alone: solved mesh (.vtu with point data displacement) → field → resampled image/labels");
  c->add_option("--mesh", a->in.mesh, "solved mesh, e.g. register's mesh_preop.vtu")->required()->check(CLI::ExistingFile);
  c->add_option("--image", a->in.image, "preop image to warp")->required()->check(CLI::ExistingFile);
  c->add_option("--labels", a->in.labels, "preop labelmap to warp")->check(CLI::ExistingFile);
  c->add_option("--label-table", a->in.labelTable, "names of the labels' segments: brainshift | freesurfer | a colour table file (default: a .seg.nrrd's own names, else brainshift)");
  c->add_option("--grid", a->in.grid, "image whose grid the outputs use (default: the image's)")->check(CLI::ExistingFile);
  c->add_option("--interpolation", a->interpolation, "linear | bspline")->check(CLI::IsMember({"linear", "bspline"}))->capture_default_str();
  c->add_option("--out", a->out, "output directory")->required();
  c->callback([a] {
    a->in.interpolation = a->interpolation == "bspline" ? Interpolation::BSpline : Interpolation::Linear;
    for (const auto& f : runWarpJob(a->in, a->out)) std::cout << "wrote " << f.string() << "\n";
  });
}

void addReportCommand(CLI::App& app) {
  struct Args {
    ReportJobInputs in;
    std::string out, labelTable;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("report", "Report stage alone: COG shifts, Dice, Hausdorff, TRE from labelmaps on disk");
  c->add_option("--preop-labels", a->in.preopLabels, "preop labelmap")->required()->check(CLI::ExistingFile);
  c->add_option("--warped-labels", a->in.warpedLabels, "warped preop labels (register's warped_labels.nrrd)")->required()->check(CLI::ExistingFile);
  c->add_option("--intraop-labels", a->in.intraopLabels, "observed intraop labelmap")->check(CLI::ExistingFile);
  c->add_option("--field", a->in.field, "displacement field (.h5/.nrrd), for landmarks and displacement statistics")->check(CLI::ExistingFile);
  c->add_option("--preop-landmarks", a->in.preopLandmarks, "preop landmarks (.mrk.json/.fcsv)")->check(CLI::ExistingFile);
  c->add_option("--intraop-landmarks", a->in.intraopLandmarks, "intraop landmarks")->check(CLI::ExistingFile);
  c->add_option("--label-table", a->labelTable, "names of the structures: brainshift | freesurfer | a colour table file (default: a .seg.nrrd's own names, else brainshift)");
  c->add_option("--out", a->out, "output directory")->required();
  c->callback([a] {
    const std::map<Label, std::string> names =
        labelNames(a->labelTable, readSegmentation(a->in.preopLabels, rolePriority).names, a->in.preopLabels.string(),
                   "--label-table");
    for (const auto& f : runReportJob(a->in, names, a->out)) std::cout << "wrote " << f.string() << "\n";
  });
}

}  // namespace brainshift::cli
