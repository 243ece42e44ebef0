// Side-by-side benchmark (not a test): brainshift's biomechanical registration against elastix
// B-spline intensity registration (elastix_runner.h) on the same synthetic preop → intraop pair,
// in one run on one machine, both scored by case_metrics against the case's truth (and the zero
// field as the no-registration baseline). Prints the exact elastix/transformix command lines, a
// table, and writes CSV and Markdown. Options: --help.
#include <itkBinaryBallStructuringElement.h>
#include <itkBinaryDilateImageFilter.h>
#include <itkImage.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "case_metrics.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "elastix_runner.h"
#include "format_number.h"
#include "image/image_io.h"
#include "intraop_case.h"
#include "intraop_presets.h"
#include "intraop_writer.h"
#include "parse_command_line.h"
#include "phantom.h"
#include "phantom_writer.h"
#include "pipeline/register_job.h"
#include "timed_process.h"
#include "warp/displacement_field_io.h"

using namespace brainshift;
using namespace brainshift::bench;
namespace fs = std::filesystem;

namespace {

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

// brainshift: runRegistration with default options into `out`.
MethodRun runBrainshift(const CaseTruth& truth, const fs::path& out) {
  RegistrationInputs in;
  in.preopImage = truth.dir / "preop_t1.nrrd";
  in.preopLabels = truth.dir / "preop_labels.nrrd";
  in.evidence.surface = truth.dir / "exposed_cortex.vtp";
  in.intraopLabels = truth.dir / "intraop_labels.nrrd";  // report only, never a load
  in.intraopImage = truth.dir / "intraop_t1.nrrd";
  std::printf("brainshift: runRegistration (default options) -> %s\n", out.c_str());
  std::fflush(stdout);
  MethodRun bs;
  const auto t = Clock::now();
  const double c0 = processCpuSeconds();
  const RegistrationOutcome o = runRegistration(in, RegistrationOptions{}, out);
  bs.totalSeconds = secondsSince(t);
  bs.cpuSeconds = processCpuSeconds() - c0;
  if (!o.solve.converged()) throw std::runtime_error("brainshift solve did not converge: " + o.solve.message);
  bs.stages = o.report.timings;
  bs.metrics = scoreField(truth, readDisplacementField(out / "displacement_field.nrrd"), "brainshift");
  return bs;
}

// elastix: fixed = intraop T1, moving = preop T1 (with the brain mask when maskDilationMm ≥ 0);
// transformix -def all. Its stages: the mask, the two programs and the read of the field.
MethodRun runPeer(const CaseTruth& truth, ElastixOptions options, double maskDilationMm, const fs::path& out,
                  ElastixRun& run) {
  MethodRun ex;
  fs::remove_all(out);
  fs::create_directories(out);
  if (maskDilationMm >= 0) {
    const auto tm = Clock::now();
    options.movingMask = out / "preop_brain_mask.nrrd";
    writeBrainMask(truth.preopLabels, MetricsOptions{}.brainLabels, maskDilationMm, options.movingMask);
    ex.stages.push_back({"mask", secondsSince(tm)});
  }
  options.echoCommands = true;
  run = runElastix(truth, options, out, "elastix");
  if (!run.ok) throw std::runtime_error("elastix + transformix: " + run.status);
  ex.stages.insert(ex.stages.end(), run.stages.begin(), run.stages.end());
  ex.stages.push_back({"read", run.readSeconds});
  for (const auto& s : ex.stages) ex.totalSeconds += s.seconds;
  ex.cpuSeconds = run.cpuSeconds;
  ex.metrics = run.metrics;
  return ex;
}

// No registration: the zero field, scored.
MethodRun noRegistration(const CaseTruth& truth) {
  DisplacementImage zero;
  zero.geometry = truth.trueField.geometry;
  zero.data.assign(zero.geometry.voxelCount(), Eigen::Vector3f::Zero());
  MethodRun none;
  none.metrics = scoreField(truth, zero, "none");
  return none;
}

const StructureMetrics& structure(const CaseMetrics& m, const std::string& name) {
  if (const StructureMetrics* s = findStructure(m, name)) return *s;
  throw std::runtime_error("no structure " + name);
}

std::string fmt(const char* f, double v) { return formatNumber(v, f); }
std::string vec(const Eigen::Vector3d& v) { return fmt("%.2f", v.x()) + ", " + fmt("%.2f", v.y()) + ", " + fmt("%.2f", v.z()); }
std::string ratio(double num, double den) { return den > 0 ? fmt("%.2f", num / den) : "—"; }

// A side-by-side row, shared by the terminal table and the Markdown.
struct Row {
  std::string name, none, bs, ex, ratio;
};

std::vector<Row> sideBySide(const MethodRun& none, const MethodRun& bs, const MethodRun& ex) {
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
  return rows;
}

void writeCsv(const fs::path& path, const MethodRun& none, const MethodRun& bs, const MethodRun& ex) {
  std::ofstream csv(path);
  writeMetricsCsvHeader(csv);
  for (const MethodRun* m : {&none, &bs, &ex}) writeMetricsCsvRows(csv, m->metrics);
  for (const auto& [method, m] : {std::pair<const char*, const MethodRun*>{"brainshift", &bs}, {"elastix", &ex}}) {
    for (const auto& s : m->stages) csv << method << ",time," << s.name << "_s," << s.seconds << '\n';
    csv << method << ",time,total_s," << m->totalSeconds << '\n';
    csv << method << ",time,cpu_s," << m->cpuSeconds << '\n';
  }
  if (!csv) throw OutputError("cannot write " + path.string());
}

// Where and how the comparison ran, for the Markdown's first line.
struct Setting {
  fs::path caseDir;
  int threads = 0;
  double loadStart = -1, loadEnd = -1;  // 1-min load average: other jobs on the machine
};

void writeMarkdown(const fs::path& path, const Setting& s, const ElastixRun& run, const std::vector<Row>& rows,
                   const MethodRun& bs, const MethodRun& ex) {
  std::ofstream md(path);
  md << "Case `" << s.caseDir.filename().string() << "`, " << s.threads << " threads each, load average "
     << fmt("%.2f", s.loadStart) << " → " << fmt("%.2f", s.loadEnd) << " on " << sysconf(_SC_NPROCESSORS_ONLN)
     << " cores. elastix:\n\n    " << run.elastixCommand << "\n    " << run.transformixCommand << "\n\n";
  md << "| | no registration | brainshift | elastix | elastix / brainshift |\n|---|---:|---:|---:|---:|\n";
  auto cell = [](std::string c) {  // a literal | (as in |d − d_true|) would end the cell
    for (std::size_t p = c.find('|'); p != std::string::npos; p = c.find('|', p + 2)) c.insert(p, "\\");
    return c;
  };
  for (const Row& r : rows)
    md << "| " << cell(r.name) << " | " << r.none << " | " << r.bs << " | " << r.ex << " | " << r.ratio << " |\n";
  md << "\nbrainshift stages:";
  for (const auto& st : bs.stages) md << " " << st.name << " " << fmt("%.2f", st.seconds) << " s;";
  md << " elastix stages:";
  for (const auto& st : ex.stages) md << " " << st.name << " " << fmt("%.2f", st.seconds) << " s;";
  md << "\n";
  if (!md) throw OutputError("cannot write " + path.string());
}

}  // namespace

int main(int argc, char** argv) {
  std::string caseDir, work, csvPath = "bench_elastix.csv", mdPath;
  std::vector<std::string> params{(fs::path(BRAINSHIFT_SOURCE_DIR) / "tools/bench/elastix/bspline_mi.txt").string()};
  ElastixOptions elastix;
  double maskDilationMm = -1;  // < 0: no moving mask
  bool skipBrainshift = false;
  CLI::App app{"bench_elastix: brainshift's biomechanical registration against elastix B-spline registration on one "
               "synthetic case, both scored against its truth; prints a table, writes CSV and Markdown"};
  app.add_option("--case", caseDir, "a `brainshift phantom --intraop PRESET` directory (read only); absent: the "
                                    "default case is generated into the work directory (2-5 min)");
  app.add_option("--work", work, "where the brainshift and elastix outputs go (default: a per-process temp directory)");
  app.add_option("--out", csvPath, "CSV file to write")->capture_default_str();
  app.add_option("--md", mdPath, "also write the table as Markdown to this file");
  app.add_option("--params", params, "elastix parameter files, one stage each, comma separated")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--threads", elastix.threads, "threads of both methods (OpenMP for brainshift, -threads for elastix)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  app.add_option("--elastix", elastix.elastix, "the elastix program (looked up on PATH)")->capture_default_str();
  app.add_option("--transformix", elastix.transformix, "the transformix program (looked up on PATH)")
      ->capture_default_str();
  app.add_option("--moving-mask-mm", maskDilationMm, "give elastix a moving mask: the preop brain (labels 1-4, which "
                                                     "brainshift reads too) dilated by this many mm (default: no mask)");
  app.add_flag("--skip-brainshift", skipBrainshift, "elastix and the zero field only (parameter tuning; no table)");
  if (const auto rc = parseCommandLine(app, argc, argv)) return *rc;
  elastix.parameterFiles.assign(params.begin(), params.end());
  if (work.empty()) work = (fs::temp_directory_path() / ("brainshift_bench_elastix_" + std::to_string(getpid()))).string();
  fs::create_directories(work);
  omp_set_num_threads(elastix.threads);

  try {
    Setting setting;
    setting.threads = elastix.threads;
    setting.caseDir = caseDir;
    if (caseDir.empty()) {
      setting.caseDir = fs::path(work) / "case";
      std::printf("no --case: generating the default intraop case into %s (2-5 min)...\n", setting.caseDir.c_str());
      std::fflush(stdout);
      const auto t = Clock::now();
      generateDefaultCase(setting.caseDir);
      std::printf("generated in %.1f s\n", secondsSince(t));
    }
    getloadavg(&setting.loadStart, 1);
    const CaseTruth truth = loadCaseTruth(setting.caseDir);
    std::printf("case %s; %d threads for both methods (OpenMP / elastix -threads)\n\n", setting.caseDir.c_str(),
                setting.threads);

    const MethodRun bs = skipBrainshift ? MethodRun{} : runBrainshift(truth, fs::path(work) / "brainshift");
    ElastixRun run;
    const MethodRun ex = runPeer(truth, elastix, maskDilationMm, fs::path(work) / "elastix", run);
    const MethodRun none = noRegistration(truth);

    getloadavg(&setting.loadEnd, 1);
    std::printf("\nload average (1 min) %.2f at the start, %.2f at the end, on %ld cores\n", setting.loadStart,
                setting.loadEnd, sysconf(_SC_NPROCESSORS_ONLN));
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

    const std::vector<Row> rows = sideBySide(none, bs, ex);
    std::printf("\n%-46s %-20s %-20s %-20s %s\n", "", "none", "brainshift", "elastix", "elastix/brainshift");
    for (const Row& r : rows)
      std::printf("%-46s %-20s %-20s %-20s %s\n", r.name.c_str(), r.none.c_str(), r.bs.c_str(), r.ex.c_str(),
                  r.ratio.c_str());
    writeCsv(csvPath, none, bs, ex);
    std::printf("\nwrote %s\n", csvPath.c_str());
    if (!mdPath.empty()) {
      writeMarkdown(mdPath, setting, run, rows, bs, ex);
      std::printf("wrote %s\n", mdPath.c_str());
    }
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "bench_elastix: %s\n", ex.what());
    return 1;
  }
  return 0;
}
