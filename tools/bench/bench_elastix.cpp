// Side-by-side benchmark (not a test): brainshift's biomechanical registration against elastix
// B-spline intensity registration on the same synthetic preop → intraop pair, in one run on one
// machine, both scored by case_metrics against the case's truth (and the zero field as the
// no-registration baseline). Prints the exact elastix/transformix command lines, a table, and
// writes CSV and Markdown.
//
// Usage: bench_elastix [--case DIR] [--work DIR] [--out FILE.csv] [--md FILE.md]
//                      [--params P1.txt[,P2.txt…]] [--threads N] [--elastix BIN] [--transformix BIN]
//   --case     a `brainshift phantom --intraop PRESET` directory (read only); absent: the default
//              case is generated into the work directory (2–5 min)
//   --work     where the brainshift and elastix outputs go (default: a per-process temp dir)
//   --params   elastix parameter files, one stage each (default tools/bench/elastix/bspline_mi.txt)
//   --threads  threads of both methods (OpenMP for brainshift, -threads for elastix); default 2
//   --moving-mask-mm MM  give elastix a moving mask: the preop brain (labels 1–4, which
//              brainshift reads too) dilated by MM mm; default none
//   --skip-brainshift    elastix and the zero field only (parameter tuning; no table)
#include <itkBinaryBallStructuringElement.h>
#include <itkBinaryDilateImageFilter.h>
#include <itkImage.h>
#include <omp.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "case_metrics.h"
#include "core/error.h"
#include "image/image_io.h"
#include "intraop_case.h"
#include "intraop_presets.h"
#include "intraop_writer.h"
#include "phantom.h"
#include "phantom_writer.h"
#include "pipeline/register_job.h"
#include "warp/displacement_field_io.h"

using namespace brainshift;
using namespace brainshift::bench;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// User + system CPU seconds of this process (RUSAGE_SELF) or of its finished children.
double cpuSeconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs a shell command; throws with the log's name when it fails.
void run(const std::string& cmd, const fs::path& log) {
  const std::string full = cmd + " > " + quote(log.string()) + " 2>&1";
  const int rc = std::system(full.c_str());
  if (rc == -1 || !WIFEXITED(rc) || WEXITSTATUS(rc) != 0)
    throw std::runtime_error("command failed (status " + std::to_string(rc) + "), see " + log.string() + ": " + cmd);
}

// The default intraop case, as `brainshift phantom --out DIR --intraop default` writes it.
void generateDefaultCase(const fs::path& dir) {
  const IntraopPreset preset = intraopPreset("default");
  PhantomOptions po;
  if (preset.placesTumour) {
    po.tumourCentre = preset.tumourCentre;
    po.tumourDiameter = preset.tumourDiameter;
  }
  const PhantomCase p = makePhantom(po);
  writePhantomCase(p, po, dir);
  IntraopOptions io = preset.intraop;
  io.seed = po.seed;
  const IntraopCase ic = makeIntraopCase(po, p, io);
  if (!ic.truth.solve.converged()) throw std::runtime_error("intraop truth solve did not converge: " + ic.truth.solve.message);
  writeIntraopCase(ic, dir);
}

// Moving-image mask for elastix: preop voxels whose label is in `labels` (the brain),
// dilated by `dilationMm` (itk::BinaryDilateImageFilter, ball) so that the cortex edge and its
// CSF rim stay inside. Uses only the preop labelmap, which brainshift also reads.
void writeBrainMask(const LabelImage& preop, const std::vector<Label>& labels, double dilationMm, const fs::path& path) {
  using ItkLabel = itk::Image<Label, 3>;
  auto img = ItkLabel::New();
  ItkLabel::RegionType region;
  ItkLabel::SpacingType spacing;
  ItkLabel::PointType origin;
  ItkLabel::DirectionType dir;
  using Ball = itk::BinaryBallStructuringElement<Label, 3>;
  Ball::SizeType radius;
  for (int a = 0; a < 3; ++a) {
    region.SetSize(a, static_cast<itk::SizeValueType>(preop.geometry.size[a]));
    spacing[a] = preop.geometry.spacing[a];
    origin[a] = preop.geometry.origin[a];
    for (int b = 0; b < 3; ++b) dir(a, b) = preop.geometry.direction(a, b);
    radius[a] = static_cast<itk::SizeValueType>(std::lround(dilationMm / preop.geometry.spacing[a]));
  }
  img->SetRegions(region);
  img->SetSpacing(spacing);
  img->SetOrigin(origin);
  img->SetDirection(dir);
  img->Allocate();
  Label* buf = img->GetBufferPointer();
  for (std::size_t v = 0; v < preop.data.size(); ++v)
    buf[v] = std::find(labels.begin(), labels.end(), preop.data[v]) != labels.end() ? 1 : 0;
  LabelImage mask{preop.geometry, {}};
  if (dilationMm > 0) {
    Ball ball;
    ball.SetRadius(radius);
    ball.CreateStructuringElement();
    auto dilate = itk::BinaryDilateImageFilter<ItkLabel, ItkLabel, Ball>::New();
    dilate->SetInput(img);
    dilate->SetKernel(ball);
    dilate->SetForegroundValue(1);
    dilate->Update();
    const Label* out = dilate->GetOutput()->GetBufferPointer();
    mask.data.assign(out, out + preop.data.size());
  } else {
    mask.data.assign(buf, buf + preop.data.size());
  }
  writeLabelImage(mask, path);
}

struct MethodRun {
  CaseMetrics metrics;
  std::vector<StageTime> stages;  // wall time per stage, s
  double totalSeconds = 0;        // whole method, wall, s
  double cpuSeconds = 0;          // whole method, CPU (user + system, all threads), s
};

const StructureMetrics& structure(const CaseMetrics& m, const std::string& name) {
  for (const auto& s : m.structures)
    if (s.name == name) return s;
  throw std::runtime_error("no structure " + name);
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string vec(const Eigen::Vector3d& v) { return fmt("%.2f", v.x()) + ", " + fmt("%.2f", v.y()) + ", " + fmt("%.2f", v.z()); }
std::string ratio(double num, double den) { return den > 0 ? fmt("%.2f", num / den) : "—"; }

}  // namespace

int main(int argc, char** argv) {
  fs::path caseDir, work, csvPath = "bench_elastix.csv", mdPath;
  std::vector<fs::path> params;
  std::string elastixBin = "elastix", transformixBin = "transformix";
  int threads = 2;
  double maskDilationMm = -1;  // < 0: no moving mask
  bool skipBrainshift = false;
  auto usage = [] {
    std::fprintf(stderr,
                 "usage: bench_elastix [--case DIR] [--work DIR] [--out FILE.csv] [--md FILE.md] "
                 "[--params P1.txt[,P2.txt]] [--threads N] [--elastix BIN] [--transformix BIN] "
                 "[--moving-mask-mm MM] [--skip-brainshift]\n");
    return 2;
  };
  for (int i = 1; i < argc; ++i) try {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--case") caseDir = next();
    else if (a == "--work") work = next();
    else if (a == "--out") csvPath = next();
    else if (a == "--md") mdPath = next();
    else if (a == "--threads") threads = std::stoi(next());
    else if (a == "--moving-mask-mm") maskDilationMm = std::stod(next());
    else if (a == "--skip-brainshift") skipBrainshift = true;
    else if (a == "--elastix") elastixBin = next();
    else if (a == "--transformix") transformixBin = next();
    else if (a == "--params") {
      std::stringstream ss(next());
      for (std::string s; std::getline(ss, s, ',');) params.emplace_back(s);
    } else {
      return usage();
    }
  } catch (const std::logic_error&) {  // std::stoi/stod on a bad number
    return usage();
  }
  if (threads < 1) return usage();
  if (params.empty()) params.push_back(fs::path(BRAINSHIFT_SOURCE_DIR) / "tools/bench/elastix/bspline_mi.txt");
  if (work.empty()) work = fs::temp_directory_path() / ("brainshift_bench_elastix_" + std::to_string(getpid()));
  fs::create_directories(work);
  omp_set_num_threads(threads);

  try {
    if (caseDir.empty()) {
      caseDir = work / "case";
      std::printf("no --case: generating the default intraop case into %s (2-5 min)...\n", caseDir.c_str());
      std::fflush(stdout);
      const auto t = Clock::now();
      generateDefaultCase(caseDir);
      std::printf("generated in %.1f s\n", since(t));
    }
    double loadStart[1] = {-1}, loadEnd[1] = {-1};  // 1-min load average: other jobs on the machine
    getloadavg(loadStart, 1);
    const CaseTruth truth = loadCaseTruth(caseDir);
    std::printf("case %s; %d threads for both methods (OpenMP / elastix -threads)\n\n", caseDir.c_str(), threads);

    // --- brainshift: runRegistration with default options --------------------------------
    MethodRun bs;
    if (!skipBrainshift) {
      RegistrationInputs in;
      in.preopImage = caseDir / "preop_t1.nrrd";
      in.preopLabels = caseDir / "preop_labels.nrrd";
      in.evidence.surface = caseDir / "exposed_cortex.vtp";
      in.intraopLabels = caseDir / "intraop_labels.nrrd";  // report only, never a load
      in.intraopImage = caseDir / "intraop_t1.nrrd";
      const fs::path out = work / "brainshift";
      std::printf("brainshift: runRegistration (default options) -> %s\n", out.c_str());
      std::fflush(stdout);
      const auto t = Clock::now();
      const double c0 = cpuSeconds(RUSAGE_SELF);
      const RegistrationOutcome o = runRegistration(in, RegistrationOptions{}, out);
      bs.totalSeconds = since(t);
      bs.cpuSeconds = cpuSeconds(RUSAGE_SELF) - c0;
      if (!o.solve.converged()) throw std::runtime_error("brainshift solve did not converge: " + o.solve.message);
      bs.stages = o.report.timings;
      bs.metrics = scoreField(truth, readDisplacementField(out / "displacement_field.nrrd"), "brainshift");
    }

    // --- elastix: fixed = intraop T1, moving = preop T1; transformix -def all ---------------
    MethodRun ex;
    std::string elastixCmd, transformixCmd;
    {
      const fs::path out = work / "elastix", tout = work / "elastix" / "transformix";
      fs::remove_all(out);
      fs::create_directories(tout);
      elastixCmd = elastixBin + " -f " + quote((caseDir / "intraop_t1.nrrd").string()) + " -m " +
                   quote((caseDir / "preop_t1.nrrd").string());
      for (const auto& p : params) elastixCmd += " -p " + quote(fs::absolute(p).string());
      if (maskDilationMm >= 0) {
        const auto tm = Clock::now();
        const fs::path mask = out / "preop_brain_mask.nrrd";
        writeBrainMask(truth.preopLabels, MetricsOptions{}.brainLabels, maskDilationMm, mask);
        elastixCmd += " -mMask " + quote(mask.string());
        ex.stages.push_back({"mask", since(tm)});
      }
      elastixCmd += " -out " + quote(out.string()) + " -threads " + std::to_string(threads);
      std::printf("elastix:     %s\n", elastixCmd.c_str());
      std::fflush(stdout);
      const double c0 = cpuSeconds(RUSAGE_CHILDREN);
      auto t = Clock::now();
      run(elastixCmd, out / "elastix_stdout.log");
      ex.stages.push_back({"elastix", since(t)});
      const fs::path tp = out / ("TransformParameters." + std::to_string(params.size() - 1) + ".txt");
      transformixCmd = transformixBin + " -def all -tp " + quote(tp.string()) + " -out " + quote(tout.string()) +
                       " -threads " + std::to_string(threads);
      std::printf("transformix: %s\n", transformixCmd.c_str());
      std::fflush(stdout);
      t = Clock::now();
      run(transformixCmd, tout / "transformix_stdout.log");
      ex.stages.push_back({"transformix", since(t)});
      ex.cpuSeconds = cpuSeconds(RUSAGE_CHILDREN) - c0;
      t = Clock::now();
      // transformix writes deformationField.<ResultImageFormat>: T(x) − x on the fixed grid, LPS mm.
      fs::path def;
      for (const auto& e : fs::directory_iterator(tout))
        if (e.path().stem() == "deformationField") def = e.path();
      if (def.empty()) throw std::runtime_error("transformix wrote no deformationField.* in " + tout.string());
      DisplacementImage field = readDisplacementField(def);
      ex.stages.push_back({"read", since(t)});
      for (const auto& s : ex.stages) ex.totalSeconds += s.seconds;
      ex.metrics = scoreField(truth, field, "elastix");
    }

    // --- no registration: the zero field ---------------------------------------------------
    MethodRun none;
    {
      DisplacementImage zero;
      zero.geometry = truth.trueField.geometry;
      zero.data.assign(zero.geometry.voxelCount(), Eigen::Vector3f::Zero());
      none.metrics = scoreField(truth, zero, "none");
    }

    // --- print ---------------------------------------------------------------------------------
    getloadavg(loadEnd, 1);
    std::printf("\nload average (1 min) %.2f at the start, %.2f at the end, on %ld cores\n", loadStart[0], loadEnd[0],
                sysconf(_SC_NPROCESSORS_ONLN));
    if (skipBrainshift) {  // elastix tuning: no side-by-side table
      for (const MethodRun* m : {&none, &ex}) printMetrics(std::cout, m->metrics);
      std::printf("elastix total %.2f s\n", ex.totalSeconds);
      return 0;
    }
    for (const MethodRun* m : {&none, &bs, &ex}) printMetrics(std::cout, m->metrics);
    std::printf("\nbrainshift stages:");
    for (const auto& s : bs.stages) std::printf(" %s %.2f s,", s.name.c_str(), s.seconds);
    std::printf(" total %.2f s\nelastix stages:   ", bs.totalSeconds);
    for (const auto& s : ex.stages) std::printf(" %s %.2f s,", s.name.c_str(), s.seconds);
    std::printf(" total %.2f s\n", ex.totalSeconds);

    // Side-by-side rows shared by the terminal table and the Markdown.
    struct Row {
      std::string name, none, bs, ex, ratio;
    };
    std::vector<Row> rows;
    rows.push_back({"wall time, s", "—", fmt("%.2f", bs.totalSeconds), fmt("%.2f", ex.totalSeconds),
                    ratio(ex.totalSeconds, bs.totalSeconds)});
    rows.push_back({"CPU time (user + system), s", "—", fmt("%.2f", bs.cpuSeconds), fmt("%.2f", ex.cpuSeconds),
                    ratio(ex.cpuSeconds, bs.cpuSeconds)});
    for (const auto& s : none.metrics.structures) {
      const auto& b = structure(bs.metrics, s.name);
      const auto& e = structure(ex.metrics, s.name);
      rows.push_back({s.name + " true COG shift (x, y, z), mm", vec(s.trueShift), "", "", ""});
      rows.push_back({s.name + " COG error vs truth (x, y, z), mm", vec(s.cogErrorVsTruth), vec(b.cogErrorVsTruth),
                      vec(e.cogErrorVsTruth), ""});
      rows.push_back({s.name + " COG error vs truth, mm", fmt("%.2f", s.cogErrorVsTruthMm), fmt("%.2f", b.cogErrorVsTruthMm),
                      fmt("%.2f", e.cogErrorVsTruthMm), ratio(e.cogErrorVsTruthMm, b.cogErrorVsTruthMm)});
      rows.push_back({s.name + " COG error vs observed labelmap, mm", fmt("%.2f", s.cogErrorVsObservedMm),
                      fmt("%.2f", b.cogErrorVsObservedMm), fmt("%.2f", e.cogErrorVsObservedMm),
                      ratio(e.cogErrorVsObservedMm, b.cogErrorVsObservedMm)});
      rows.push_back({s.name + " Dice", fmt("%.3f", s.dice), fmt("%.3f", b.dice), fmt("%.3f", e.dice), ""});
      rows.push_back({s.name + " HD95, mm", fmt("%.2f", s.hausdorff95Mm), fmt("%.2f", b.hausdorff95Mm),
                      fmt("%.2f", e.hausdorff95Mm), ""});
    }
    const CaseMetrics &n = none.metrics, &b = bs.metrics, &e = ex.metrics;
    rows.push_back({"|d − d_true| mean in the brain, mm", fmt("%.3f", n.fieldErrorMeanMm), fmt("%.3f", b.fieldErrorMeanMm),
                    fmt("%.3f", e.fieldErrorMeanMm), ratio(e.fieldErrorMeanMm, b.fieldErrorMeanMm)});
    rows.push_back({"|d − d_true| 95th percentile, mm", fmt("%.3f", n.fieldErrorP95Mm), fmt("%.3f", b.fieldErrorP95Mm),
                    fmt("%.3f", e.fieldErrorP95Mm), ratio(e.fieldErrorP95Mm, b.fieldErrorP95Mm)});
    rows.push_back({"|d − d_true| max, mm", fmt("%.2f", n.fieldErrorMaxMm), fmt("%.2f", b.fieldErrorMaxMm),
                    fmt("%.2f", e.fieldErrorMaxMm), ""});
    rows.push_back({"landmark TRE mean (" + std::to_string(b.tre.count) + " pairs), mm", fmt("%.2f", n.tre.meanMm),
                    fmt("%.2f", b.tre.meanMm), fmt("%.2f", e.tre.meanMm), ratio(e.tre.meanMm, b.tre.meanMm)});
    rows.push_back({"landmark TRE max, mm", fmt("%.2f", n.tre.maxMm), fmt("%.2f", b.tre.maxMm), fmt("%.2f", e.tre.maxMm),
                    ratio(e.tre.maxMm, b.tre.maxMm)});

    std::printf("\n%-46s %-20s %-20s %-20s %s\n", "", "none", "brainshift", "elastix", "elastix/brainshift");
    for (const Row& r : rows)
      std::printf("%-46s %-20s %-20s %-20s %s\n", r.name.c_str(), r.none.c_str(), r.bs.c_str(), r.ex.c_str(),
                  r.ratio.c_str());

    std::ofstream csv(csvPath);
    writeMetricsCsvHeader(csv);
    for (const MethodRun* m : {&none, &bs, &ex}) writeMetricsCsvRows(csv, m->metrics);
    for (const auto& s : bs.stages) csv << "brainshift,time," << s.name << "_s," << s.seconds << '\n';
    csv << "brainshift,time,total_s," << bs.totalSeconds << '\n';
    csv << "brainshift,time,cpu_s," << bs.cpuSeconds << '\n';
    for (const auto& s : ex.stages) csv << "elastix,time," << s.name << "_s," << s.seconds << '\n';
    csv << "elastix,time,total_s," << ex.totalSeconds << '\n';
    csv << "elastix,time,cpu_s," << ex.cpuSeconds << '\n';
    if (!csv) throw OutputError("cannot write " + csvPath.string());
    std::printf("\nwrote %s\n", csvPath.c_str());

    if (!mdPath.empty()) {
      std::ofstream md(mdPath);
      md << "Case `" << caseDir.filename().string() << "`, " << threads << " threads each, load average "
         << fmt("%.2f", loadStart[0]) << " → " << fmt("%.2f", loadEnd[0]) << " on " << sysconf(_SC_NPROCESSORS_ONLN)
         << " cores. elastix:\n\n    " << elastixCmd
         << "\n    " << transformixCmd << "\n\n";
      md << "| | no registration | brainshift | elastix | elastix / brainshift |\n|---|---:|---:|---:|---:|\n";
      auto cell = [](std::string c) {  // a literal | (as in |d − d_true|) would end the cell
        for (std::size_t p = c.find('|'); p != std::string::npos; p = c.find('|', p + 2)) c.insert(p, "\\");
        return c;
      };
      for (const Row& r : rows)
        md << "| " << cell(r.name) << " | " << r.none << " | " << r.bs << " | " << r.ex << " | " << r.ratio << " |\n";
      md << "\nbrainshift stages:";
      for (const auto& s : bs.stages) md << " " << s.name << " " << fmt("%.2f", s.seconds) << " s;";
      md << " elastix stages:";
      for (const auto& s : ex.stages) md << " " << s.name << " " << fmt("%.2f", s.seconds) << " s;";
      md << "\n";
      if (!md) throw OutputError("cannot write " + mdPath.string());
      std::printf("wrote %s\n", mdPath.c_str());
    }
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bench_elastix: %s\n", ex.what());
    return 1;
  }
  return 0;
}
