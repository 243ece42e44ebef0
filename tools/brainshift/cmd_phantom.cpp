// `brainshift phantom`: synthetic brain case (preop T1 + labelmap + Slicer segmentation).
#include <iostream>

#include "commands.h"
#include "phantom.h"
#include "phantom_writer.h"

namespace brainshift::cli {

void addPhantomCommand(CLI::App& app) {
  struct Args {
    std::string out;
    PhantomOptions o;
    std::vector<double> centre;
  };
  auto a = std::make_shared<Args>();
  auto* c = app.add_subcommand("phantom", "Synthetic brain phantom: T1-like image, labelmap, .seg.nrrd (LPS)");
  c->add_option("--out", a->out, "output case directory (created if missing)")->required();
  c->add_option("--seed", a->o.seed, "random seed (noise, gyri pattern)")->capture_default_str();
  c->add_option("--spacing", a->o.spacing, "isotropic voxel size, mm")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--tumour-centre", a->centre, "tumour centre X,Y,Z in LPS mm")->delimiter(',')->expected(3);
  c->add_option("--tumour-diameter", a->o.tumourDiameter, "tumour diameter, mm")->check(CLI::PositiveNumber)->capture_default_str();
  c->add_option("--tilt-deg", a->o.tiltDeg, "rotate the voxel grid (non-identity direction) by this angle; anatomy stays put")->capture_default_str();
  c->add_option("--noise", a->o.noiseSigma, "T1 noise standard deviation")->check(CLI::NonNegativeNumber)->capture_default_str();
  c->callback([a] {
    if (a->centre.size() == 3) a->o.tumourCentre = Eigen::Vector3d(a->centre[0], a->centre[1], a->centre[2]);
    std::cerr << "generating phantom (spacing " << a->o.spacing << " mm, seed " << a->o.seed << ")...\n";
    const PhantomCase p = makePhantom(a->o);
    writePhantomCase(p, a->o, a->out);
    std::cout << "wrote " << a->out << "/{preop_t1.nrrd, preop_labels.nrrd, preop_labels.seg.nrrd, case.json}\n";
  });
}

}  // namespace brainshift::cli
