// Meshing benchmark (not a test): default phantom meshed at several sizes; prints a table
// and writes CSV. Usage: bench_mesh [--out FILE.csv] [--sizes 6,4,3,2] [--smooth-mm S] [--no-optimise]
// [--sliver-bound DEG] (perturbation and exudation target, default ImageMeshOptions' 7°)
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mesh/image_mesher.h"
#include "mesh/mesh_quality.h"
#include "phantom.h"

using namespace brainshift;

int main(int argc, char** argv) {
  std::string csv = "bench_mesh.csv";
  std::vector<double> sizes{6, 4, 3, 2};
  bool verbose = false;
  ImageMeshOptions base;
  base.labels = {kParenchyma, kVentricles, kTumour, kBrainstem};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) csv = argv[++i];
    else if (a == "--sizes" && i + 1 < argc) {
      sizes.clear();
      std::stringstream ss(argv[++i]);
      for (std::string s; std::getline(ss, s, ',');) sizes.push_back(std::stod(s));
    } else if (a == "--smooth-mm" && i + 1 < argc) base.labelSmoothingMm = std::stod(argv[++i]);
    else if (a == "--no-optimise") base.perturb = base.exude = false;
    else if (a == "--sliver-bound" && i + 1 < argc) base.sliverBoundDeg = std::stod(argv[++i]);
    else if (a == "--no-perturb") base.perturb = false;
    else if (a == "--facet-distance" && i + 1 < argc) base.facetDistanceMm = std::stod(argv[++i]);
    else if (a == "--verbose") verbose = true;
    else {
      std::fprintf(stderr,
                   "usage: bench_mesh [--out FILE.csv] [--sizes 6,4,3,2] [--smooth-mm S] [--no-optimise] "
                   "[--sliver-bound DEG]\n");
      return 2;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  const PhantomCase ph = makePhantom(PhantomOptions{});
  const double tPhantom = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
