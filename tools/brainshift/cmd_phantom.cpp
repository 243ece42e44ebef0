// `brainshift phantom`: synthetic brain case (preop T1 + labelmap + Slicer segmentation),
// and with --intraop PRESET its intraop half (degraded T1, labels, exposed cortex, truth/).
#include <iostream>
#include <optional>

#include "commands.h"
#include "intraop_case.h"
#include "intraop_presets.h"
#include "intraop_writer.h"
#include "phantom.h"
#include "phantom_writer.h"

namespace brainshift::cli {

void addPhantomCommand(CLI::App& app) {
  struct Args {
    std::string out;
    PhantomOptions o;
    std::vector<double> centre;
    std::string preset;
    std::optional<double> depth, radius, meshSize, tolerance, sliceSpacing;
    bool noRigid = false, noContact = false, verbose = false;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("phantom", "Synthetic brain phantom: T1-like image, labelmap, .seg.nrrd (LPS); "
                                          "with --intraop also the intraop half and its ground truth");
  c->add_option("--out", a->out, "output case directory (created if missing)")->required();
  c->add_option("--seed", a->o.seed, "random seed (noise, gyri pattern, landmarks)")->capture_default_str();
  c->add_option("--spacing", a->o.spacing, "isotropic voxel size, mm")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--tumour-centre", a->centre, "tumour centre X,Y,Z in LPS mm (overrides a preset's)")->delimiter(',')->expected(3);
  c->add_option("--tumour-diameter", a->o.tumourDiameter, "tumour diameter, mm")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--tilt-deg", a->o.tiltDeg, "rotate the voxel grid (non-identity direction) by this angle; anatomy stays put")->capture_default_str();
  c->add_option("--noise", a->o.noiseSigma, "T1 noise standard deviation")->check(CLI::NonNegativeNumber)->capture_default_str();
  c->add_option("--intraop", a->preset,
                "also write the intraop half with this preset: small (~5 mm), default (~8 mm), large (~15 mm), "
                "near (tumour under the craniotomy), deep (tumour far below it)");
  c->add_option("--depth", a->depth, "intraop: cortex sinking at the craniotomy centre, mm (overrides the preset)");
  c->add_option("--radius", a->radius, "intraop: craniotomy radius, mm (overrides the preset)");
  c->add_option("--truth-mesh-size", a->meshSize, "intraop: truth mesh cell size, mm (default 3)");
  c->add_option("--truth-tolerance", a->tolerance, "intraop: truth solve error bound, mm (default 0.002)");
  c->add_option("--slice-spacing", a->sliceSpacing, "intraop: T1 slice spacing, mm (default 2.5)");
  c->add_flag("--no-rigid", a->noRigid, "intraop: no whole-brain rigid motion");
  c->add_flag("--no-contact", a->noContact, "intraop: no skull contact in the truth model (faster, less physical)");
  c->add_flag("--verbose", a->verbose, "intraop: truth solver progress on stderr");
  c->callback([a] {
    std::optional<IntraopPreset> preset;
    if (!a->preset.empty()) {
      preset = intraopPreset(a->preset);  // InputError naming 'preset' before any work
      if (preset->placesTumour && a->centre.size() != 3) {
        a->o.tumourCentre = preset->tumourCentre;
        a->o.tumourDiameter = preset->tumourDiameter;
      }
    }
    if (a->centre.size() == 3) a->o.tumourCentre = Eigen::Vector3d(a->centre[0], a->centre[1], a->centre[2]);
    std::cerr << "generating phantom (spacing " << a->o.spacing << " mm, seed " << a->o.seed << ")...\n";
    const PhantomCase p = makePhantom(a->o);
    writePhantomCase(p, a->o, a->out);
    std::cout << "wrote " << a->out << "/{preop_t1.nrrd, preop_labels.nrrd, preop_labels.seg.nrrd, case.json}\n";
    if (!preset) return;
    IntraopOptions io = preset->intraop;
    io.seed = a->o.seed;
    if (a->depth) io.craniotomy.depthMm = *a->depth;
    if (a->radius) io.craniotomy.radiusMm = *a->radius;
    if (a->meshSize) io.model.meshSizeMm = *a->meshSize;
    if (a->tolerance) io.model.toleranceMm = *a->tolerance;
    if (a->sliceSpacing) io.imaging.sliceSpacingMm = *a->sliceSpacing;
    if (a->noRigid) io.rigid = RigidMotion{};
    if (a->noContact) io.model.skullContact = false;
    io.model.verbose = a->verbose;
    std::cerr << "generating intraop half (preset " << io.preset << ")...\n";
    const IntraopCase ic = makeIntraopCase(a->o, p, io);
    if (!ic.truth.solve.converged())
      throw NumericalFailure("intraop truth solve did not converge: " + ic.truth.solve.message);
    writeIntraopCase(ic, a->out);
    std::cout << "wrote " << a->out << "/{intraop_t1.nrrd, intraop_labels.nrrd, intraop_labels.seg.nrrd, "
              << "exposed_cortex.vtp, truth/} in " << ic.timings.total << " s (" << ic.truth.solve.message << ")\n";
  });
}

}  // namespace brainshift::cli
