#include "register_sweep.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "core/error.h"
#include "elastix_runner.h"
#include "format_number.h"
#include "timed_process.h"
#include "warp/displacement_field_io.h"

namespace brainshift::bench {

namespace fs = std::filesystem;

double Run::totalSeconds() const {
  double t = 0;
  for (const auto& [k, v] : stage) t += v;
  return t;
}

double Run::stageSeconds(const std::string& name) const {
  const auto it = stage.find(name);
  return it == stage.end() ? NAN : it->second;
}

std::vector<Config> sweepConfigs(double referenceMm, const std::vector<double>& meshSizes) {
  std::vector<Config> v;
  auto add = [&](std::string group, std::string name, std::vector<std::string> extra, double size) {
    Config c;
    c.group = std::move(group);
    c.name = std::move(name);
    c.sizeMm = size;
    c.args = {"--mesh-size-mm", formatNumber(size)};
    c.args.insert(c.args.end(), extra.begin(), extra.end());
    v.push_back(c);
    return &v.back();
  };
  add("reference", "reference", {"--tolerance-mm", "0.002"}, referenceMm)->solver = "DR 0.002";
  Config peer;
  peer.group = "peer";
  peer.name = "elastix_ncc";
  peer.label = "elastix B-spline, normalised correlation, 15 mm grid (bspline_ncc.txt) + transformix";
  peer.args = {(fs::path(BRAINSHIFT_SOURCE_DIR) / "tools/bench/elastix/bspline_ncc.txt").string()};
  peer.material = peer.structures = peer.element = peer.solver = "";
  peer.sizeMm = NAN;
  bool peerAdded = false;
  for (double s : meshSizes) {
    add("mesh", "mesh_" + formatNumber(s), {}, s);
    if (v.back().name == kDefaultRun) v.push_back(peer), peerAdded = true;
  }
  if (!peerAdded) v.push_back(peer);
  for (double s : {6.0, 4.0}) {
    auto* c = add("refine", "refine_" + formatNumber(s) + "_2.5", {"--refine-evidence-mm", "2.5"}, s);
    c->element = "averaged-pressure, 2.5 mm at the craniotomy";
  }
  add("refine", "tumour_4_2.5", {"--label-size", "3:2.5"}, 4.0)->element = "averaged-pressure, tumour 2.5 mm";
  for (double s : {6.0, 4.0})
    add("element", "linear_" + formatNumber(s), {"--element", "linear"}, s)->element = "linear";
  add("element", "quadratic_6", {"--element", "quadratic"}, 6.0)->element = "quadratic";
  for (double t : {0.1, 0.03, 0.003})
    add("tolerance", "tol_" + formatNumber(t), {"--tolerance-mm", formatNumber(t)}, 4.0)->solver = "DR " + formatNumber(t);
  // Newton does not converge on the faceted skull (docs/benchmarks.md): the solvers are
  // compared on the smoothed skull and without the skull, DR beside Newton.
  for (const char* skull : {"smoothed_skull", "no_contact"})
    for (const char* solver : {"newton", "dr"}) {
      const bool smoothed = std::string(skull) == "smoothed_skull";
      auto* c = add("solver", std::string(solver) + "_6_" + skull,
                    smoothed ? std::vector<std::string>{"--skull-surface", "smoothed"} : std::vector<std::string>{"--no-contact"},
                    6.0);
      if (std::string(solver) == "newton") c->args.insert(c->args.end(), {"--solver", "newton"});
      c->solver = std::string(solver) == "newton" ? "Newton" : "DR 0.01";
      c->structures = smoothed ? "all, smoothed skull" : "all, no skull contact";
    }
  // Against the default (Ogden, the mesh group's 5 mm row), at the default size.
  add("material", "neo_hookean_5", {"--parenchyma", "neo-hookean"}, 5.0)->material = "neo-Hookean";
  add("material", "bimodular_5", {"--parenchyma", "bimodular"}, 5.0)->material = "bimodular";
  add("structures", "parenchyma_only_4", {"--ventricle-e", "0", "--tumour-stiffness", "1"}, 4.0)->structures =
      "parenchyma only";
  add("structures", "ventricles_soft_4", {"--tumour-stiffness", "1"}, 4.0)->structures = "+ ventricles soft";
  add("structures", "ventricles_void_4", {"--void-labels", "2", "--tumour-stiffness", "1"}, 4.0)->structures =
      "+ ventricles void";
  add("structures", "ventricles_void_tumour_4", {"--void-labels", "2"}, 4.0)->structures = "+ ventricles void + tumour";
  auto* one = add("threads", "threads1_4", {}, 4.0);
  one->threads = 1;
  return v;
}

namespace {

nlohmann::json readJson(const fs::path& p) {
  std::ifstream f(p);
  if (!f) throw InputError(p.string() + ": missing");
  return nlohmann::json::parse(f);
}

// mean and 95th percentile of |a − b| over the voxels whose truth-warped label is brain.
std::pair<double, double> fieldDifference(const CaseTruth& t, const DisplacementImage& a, const DisplacementImage& b) {
  std::vector<double> e;
  const std::set<Label> brain{1, 2, 3, 4};
  for (std::size_t i = 0; i < t.truthWarped.data.size(); ++i)
    if (brain.count(t.truthWarped.data[i]))
      e.push_back((a.data[i] - b.data[i]).cast<double>().norm());
  if (e.empty()) return {NAN, NAN};
  double mean = 0;
  for (double x : e) mean += x;
  std::nth_element(e.begin(), e.begin() + static_cast<long>(0.95 * (e.size() - 1)), e.end());
  return {mean / static_cast<double>(e.size()), e[static_cast<std::size_t>(0.95 * (e.size() - 1))]};
}

// `brainshift register` on the case with c's flags, into `out`; its field in `field` when it succeeded.
Run runRegister(const Config& c, const CaseTruth& truth, const SweepOptions& o, const fs::path& out,
                DisplacementImage& field) {
  Run r;
  r.c = c;
  const fs::path& dir = truth.dir;
  std::vector<std::string> a{o.brainshift.string(),
                             "register",
                             "--preop", (dir / "preop_t1.nrrd").string(),
                             "--labels", (dir / "preop_labels.nrrd").string(),
                             "--intraop-surface", (dir / "exposed_cortex.vtp").string(),
                             "--intraop-labels", (dir / "intraop_labels.nrrd").string(),
                             "--intraop-image", (dir / "intraop_t1.nrrd").string(),
                             "--out", out.string(),
                             "--no-figures", "--quiet"};
  a.insert(a.end(), c.args.begin(), c.args.end());
  a.insert(a.end(), o.extraArgs.begin(), o.extraArgs.end());
  const ProcessRun p = runTimedProcess(a, c.threads);  // its stdout (the COG table) dropped: we read report.json
  r.wallS = p.wallSeconds;
  r.peakMb = p.peakMb;
  if (fs::exists(out / "solve.json")) {
    const auto s = readJson(out / "solve.json");
    r.status = s.value("status", "?");
    r.iterations = s.value("iterations", 0);
    r.nodes = s.value("nodes", 0);
    r.tets = s.value("tets", 0);
  }
  r.ok = p.exitCode == 0 && fs::exists(out / "displacement_field.nrrd");
  if (r.ok) {
    const nlohmann::json report = readJson(out / "report.json");
    for (const auto& t : report.at("timings")) r.stage[t.at("stage").get<std::string>()] = t.at("seconds").get<double>();
    field = readDisplacementField(out / "displacement_field.nrrd");
    r.m = scoreField(truth, field, c.name);
  } else if (r.status.empty()) {
    r.status = "exit " + std::to_string(p.exitCode);
  }
  return r;
}

// The peer: elastix_runner.h with the parameter file c.args[0]; the stages are the programs'
// wall times (the benchmark's own read of the field is not timed). Throws InputError when
// elastix cannot be started.
Run runPeer(const Config& c, const CaseTruth& truth, const SweepOptions& o, const fs::path& out,
            DisplacementImage& field) {
  Run r;
  r.c = c;
  try {
    ElastixOptions eo;
    eo.elastix = o.elastix;
    eo.transformix = o.transformix;
    eo.parameterFiles = {c.args.at(0)};
    eo.threads = c.threads;
    ElastixRun e = runElastix(truth, eo, out, c.name);
    for (const StageTime& s : e.stages) {
      r.stage[s.name] = s.seconds;
      r.wallS += s.seconds;
    }
    r.peakMb = e.peakMb;
    r.ok = e.ok;
    r.status = e.status;
    r.m = e.metrics;
    field = std::move(e.field);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {  // a file-system failure must not lose the sweep
    r.ok = false;
    r.status = std::string("failed: ") + e.what();
  }
  return r;
}

}  // namespace

std::vector<Run> runSweep(const CaseTruth& truth, const std::vector<Config>& configs, const SweepOptions& options,
                          const std::function<void(const Run&)>& onRun) {
  std::vector<Run> runs;
  DisplacementImage reference;
  bool haveReference = false;
  for (const Config& c : configs) {
    if (!options.only.empty() && !options.only.count(c.group) && c.group != "reference") continue;
    const fs::path out = options.work / c.name;
    fs::remove_all(out);
    DisplacementImage field;
    Run r;
    if (c.group == "peer") {
      try {
        r = runPeer(c, truth, options, out, field);
      } catch (const InputError& e) {  // elastix missing: leave the row out, keep the sweep
        std::fprintf(stderr, "peer left out: %s\n", e.what());
        continue;
      }
    } else {
      r = runRegister(c, truth, options, out, field);
      if (r.ok && c.group == "reference") {
        reference = field;
        haveReference = true;
      }
    }
    if (r.ok && haveReference) std::tie(r.refMeanMm, r.refP95Mm) = fieldDifference(truth, field, reference);
    onRun(r);
    runs.push_back(r);
  }
  return runs;
}

}  // namespace brainshift::bench
