// Meshing benchmark (not a test): default phantom meshed at several sizes; prints a table
// and writes CSV. Options: --help.
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/stopwatch.h"
#include "mesh/image_mesher.h"
#include "mesh/mesh_quality.h"
#include "parse_command_line.h"
#include "phantom.h"

using namespace brainshift;

int main(int argc, char** argv) {
  std::string csv = "bench_mesh.csv";
  std::vector<double> sizes{6, 4, 3, 2};
  bool verbose = false;
  ImageMeshOptions base;
  base.labels = {kParenchyma, kVentricles, kTumour, kBrainstem};
  bool noOptimise = false, noPerturb = false;
  CLI::App app{"bench_mesh: the default phantom meshed (CGAL Mesh_3) at several sizes; prints a table and writes CSV"};
  app.add_option("--out", csv, "CSV file to write")->capture_default_str();
  app.add_option("--sizes", sizes, "mesh sizes, mm, comma separated")->delimiter(',')->capture_default_str();
  app.add_option("--smooth-mm", base.labelSmoothingMm, "sigma of the Gaussian label smoothing, mm (0: off)")
      ->capture_default_str();
  app.add_flag("--no-optimise", noOptimise, "skip sliver perturbation and exudation");
  app.add_flag("--no-perturb", noPerturb, "skip sliver perturbation (exudation still runs)");
  app.add_option("--sliver-bound", base.sliverBoundDeg,
                 "perturbation and exudation target: smallest dihedral angle, degrees")
      ->capture_default_str();
  app.add_option("--facet-distance", base.facetDistanceMm, "bound on the facet-centre distance to the label surface, mm "
                                                           "(<= 0: auto, 0.15 x size)")
      ->capture_default_str();
  app.add_flag("--verbose", verbose, "print each mesh's quality report too");
  if (const auto rc = bench::parseCommandLine(app, argc, argv)) return *rc;
  if (noOptimise) base.perturb = base.exude = false;
  if (noPerturb) base.perturb = false;
  const auto t0 = Clock::now();
  const PhantomCase ph = makePhantom(PhantomOptions{});
  const double tPhantom = secondsSince(t0);
  std::printf("default phantom: %d x %d x %d voxels at 1 mm, generated in %.2f s\n",
              ph.labels.geometry.size[0], ph.labels.geometry.size[1], ph.labels.geometry.size[2], tPhantom);
  std::printf("label smoothing sigma %.2f mm, facet distance %s, perturb: %s, exude: %s\n\n",
              base.labelSmoothingMm,
              base.facetDistanceMm > 0 ? (std::to_string(base.facetDistanceMm) + " mm").c_str() : "auto (0.15 x size)",
              base.perturb ? "on" : "off", base.exude ? "on" : "off");
  std::printf("%7s %8s %8s %8s %8s %8s %8s %10s %8s %6s %9s\n", "size_mm", "nodes", "tets", "weights_s",
              "refine_s", "optim_s", "total_s", "tets_per_s", "min_dih", "<10deg", "max_vol_err%");
  std::ofstream out(csv);
  out << "size_mm,nodes,tets,weights_s,refine_s,optimise_s,total_s,tets_per_s,min_dihedral_deg,"
         "tets_below_10deg,max_abs_label_volume_error_pct\n";
  for (double s : sizes) {
    ImageMeshOptions o = base;
    o.sizeMm = s;
    ImageMeshTimings tm;
    const TetMesh mesh = meshLabelImage(ph.labels, o, &tm);
    const MeshQuality q = measureQuality(mesh, &ph.labels);
    double maxErr = 0;
    for (const auto& [l, lv] : q.perLabel)
      maxErr = std::max(maxErr, std::abs(100.0 * (lv.meshMm3 - lv.voxelMm3) / lv.voxelMm3));
    std::printf("%7.1f %8d %8d %8.2f %8.2f %8.2f %8.2f %10.0f %8.2f %6d %9.2f\n", s, q.nodes, q.tets,
                tm.weights, tm.refine, tm.optimise, tm.total, q.tets / tm.total, q.minDihedralDeg,
                q.below10Deg, maxErr);
    if (verbose) std::printf("%s\n", formatQuality(q).c_str());
    out << s << ',' << q.nodes << ',' << q.tets << ',' << tm.weights << ',' << tm.refine << ','
        << tm.optimise << ',' << tm.total << ',' << q.tets / tm.total << ',' << q.minDihedralDeg << ','
        << q.below10Deg << ',' << maxErr << '\n';
  }
  std::printf("\nwrote %s\n", csv.c_str());
  return 0;
}
