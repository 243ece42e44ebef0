// Warp benchmark (not a test): resampling field of a ~105 k-tet box mesh under a smooth
// displacement on 128³ and 256³ grids, then linear image and nearest label resampling, with
// 1 and 2 threads; then the same on the default phantom (CGAL mesh, its own 1 mm grid, its
// T1 and labels) under a craniotomy-like sinking bump. Prints a table and writes CSV.
// Options: --help.
#include <itkMultiThreaderBase.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/stopwatch.h"
#include "fem/box_mesh.h"
#include "mesh/image_mesher.h"
#include "parse_command_line.h"
#include "phantom.h"
#include "timed_process.h"
#include "warp/mesh_warp.h"
#include "warp/resample.h"

using namespace brainshift;

int main(int argc, char** argv) {
  std::string csv = "bench_warp.csv";
  std::vector<int> sizes{128, 256}, threads{1, 2};
  int repeats = 3, cells = 26;
  double phantomMesh = 4.0;
  CLI::App app{"bench_warp: the resampling field of a box mesh and of the default phantom's mesh, then image and "
               "label resampling, by grid size and threads; prints a table and writes CSV"};
  app.add_option("--out", csv, "CSV file to write")->capture_default_str();
  app.add_option("--sizes", sizes, "box grid sizes, voxels per side over 200 mm, comma separated")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--threads", threads, "thread counts, comma separated")->delimiter(',')->capture_default_str();
  app.add_option("--repeats", repeats, "field computations per grid and thread count, the fastest kept (the "
                                       "resamplings run once; below 1: 1)")
      ->capture_default_str();
  app.add_option("--cells", cells, "box mesh cells per side (6 tets each)")->capture_default_str();
  app.add_option("--phantom-mesh", phantomMesh, "mesh size of the phantom case, mm (0: skip it)")->capture_default_str();
  if (const auto rc = bench::parseCommandLine(app, argc, argv)) return *rc;
  repeats = std::max(1, repeats);
  // A brain-sized box (160 mm) in a 200 mm field of view; 6 tets per cell.
  BoxMeshOptions bo;
  bo.nx = bo.ny = bo.nz = cells;
  bo.size = Eigen::Vector3d::Constant(160.0);
  bo.origin = Eigen::Vector3d::Constant(-80.0);
  bo.jitter = 0.1;
  const TetMesh mesh = boxMesh(bo);
  // Smooth displacement, up to ~8 mm, J stays near 1 (max gradient ≈ 0.1).
  Eigen::Matrix3Xd u(3, mesh.nodeCount());
  for (int n = 0; n < mesh.nodeCount(); ++n) {
    const Eigen::Vector3d X = mesh.X.col(n) / 160.0 * M_PI;
    u.col(n) = Eigen::Vector3d(6 * std::sin(X.y()) * std::cos(X.z()), 5 * std::cos(X.x()) * std::sin(X.z()),
                               -8 * std::cos(X.x()) * std::cos(X.y()));
  }
  std::printf("box mesh: %d nodes, %d tets, 160 mm; field of view 200 mm; best of %d runs\n", mesh.nodeCount(),
              mesh.tetCount(), repeats);
  std::printf("%8s %7s %7s %11s %10s %9s %9s %10s %12s %11s %9s\n", "case", "tets", "threads", "voxels", "inside",
              "inverted", "field_s", "field_cpu_s", "Mvoxel_per_s", "resample_s", "labels_s");
  std::ofstream out(csv);
  out << "case,threads,tets,voxels,inside_voxels,inverted_tets,field_s,field_cpu_s,mvoxel_per_s,resample_linear_s,"
         "resample_labels_s\n";
  // Field (best of `repeats`), then one linear image and one label resampling, per thread count.
  const auto run = [&](const std::string& name, const TetMesh& m, const Eigen::Matrix3Xd& disp,
                       const ScalarImage& moving, const LabelImage& labels) {
    const ImageGeometry& g = moving.geometry;
    for (int th : threads) {
      omp_set_num_threads(th);
      itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(th);
      double best = 1e30, bestCpu = 1e30, tResample = 0, tLabels = 0;
      MeshWarpReport rep;
      for (int r = 0; r < repeats; ++r) {
        const double c0 = bench::processCpuSeconds();
        const DisplacementImage field = meshResamplingField(m, disp, g, {}, &rep);
        bestCpu = std::min(bestCpu, bench::processCpuSeconds() - c0);
        best = std::min(best, rep.seconds);
        if (r == 0) {
          auto t0 = Clock::now();
          const ScalarImage warped = resampleImage(moving, field);
          tResample = secondsSince(t0);
          t0 = Clock::now();
          const LabelImage warpedLabels = resampleLabels(labels, field);
          tLabels = secondsSince(t0);
        }
      }
      const double mvps = static_cast<double>(g.voxelCount()) / best / 1e6;
      std::printf("%8s %7d %7d %11zu %10zu %9d %9.3f %10.3f %12.1f %11.2f %9.2f\n", name.c_str(), m.tetCount(), th,
                  g.voxelCount(), rep.insideVoxels, rep.invertedTets, best, bestCpu, mvps, tResample, tLabels);
      out << name << "," << th << "," << m.tetCount() << "," << g.voxelCount() << "," << rep.insideVoxels << ","
          << rep.invertedTets << "," << best << "," << bestCpu << "," << mvps << "," << tResample << "," << tLabels << "\n";
    }
  };
  for (int n : sizes) {
    ImageGeometry g;
    g.size = {n, n, n};
    g.spacing = Eigen::Vector3d::Constant(200.0 / n);
    g.origin = Eigen::Vector3d::Constant(-100.0 + 0.5 * g.spacing[0]);
    // Moving images on the same field of view (their content does not matter for timing).
    ScalarImage moving;
    moving.geometry = g;
    moving.data.resize(g.voxelCount());
    LabelImage labels;
    labels.geometry = g;
    labels.data.resize(g.voxelCount());
    for (std::size_t v = 0; v < moving.data.size(); ++v) {
      moving.data[v] = static_cast<float>(v % 997);
      labels.data[v] = static_cast<Label>(1 + (v / 4096) % 6);
    }
    run("box" + std::to_string(n), mesh, u, moving, labels);
  }
  if (phantomMesh > 0) {
    const PhantomCase ph = makePhantom(PhantomOptions{});
    ImageMeshOptions mo;
    mo.sizeMm = phantomMesh;
    mo.labels = {kParenchyma, kVentricles, kTumour, kBrainstem};
    const TetMesh pm = meshLabelImage(ph.labels, mo);
    // The cortex over the tumour sinks up to 8 mm: u = −8 exp(−r²/(2·35²)) ẑ about a point
    // 30 mm above the tumour (max |∇u| ≈ 0.14, so J stays positive).
    const Eigen::Vector3d c = PhantomOptions{}.tumourCentre + Eigen::Vector3d(0, 0, 30);
    Eigen::Matrix3Xd pu = Eigen::Matrix3Xd::Zero(3, pm.nodeCount());
    for (int n = 0; n < pm.nodeCount(); ++n)
      pu(2, n) = -8.0 * std::exp(-(pm.X.col(n) - c).squaredNorm() / (2 * 35.0 * 35.0));
    const auto& pg = ph.labels.geometry;
    std::printf("phantom: %d x %d x %d voxels at %.1f mm, mesh %.1f mm\n", pg.size[0], pg.size[1], pg.size[2],
                pg.spacing[0], phantomMesh);
    run("phantom", pm, pu, ph.t1, ph.labels);
  }
  std::printf("\nwrote %s\n", csv.c_str());
  return 0;
}
