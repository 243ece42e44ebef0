#include "elastix_runner.h"

#include <algorithm>
#include <cstdio>
#include <exception>

#include "core/error.h"
#include "core/stopwatch.h"
#include "timed_process.h"
#include "warp/displacement_field_io.h"

namespace brainshift::bench {

namespace fs = std::filesystem;

ElastixRun runElastix(const CaseTruth& truth, const ElastixOptions& options, const fs::path& out,
                      const std::string& method) {
  if (options.parameterFiles.empty()) throw InputError("elastix: no parameter file");
  ElastixRun r;
  const fs::path tout = out / "transformix";
  fs::create_directories(tout);
  const std::string threads = std::to_string(options.threads);
  // One program: echoed, timed, its status; false when it failed.
  auto runProgram = [&](const std::string& name, const std::vector<std::string>& argv, const std::string& line,
                        const fs::path& log) {
    if (options.echoCommands) {
      std::printf("%-13s%s\n", (name + ":").c_str(), line.c_str());
      std::fflush(stdout);
    }
    const ProcessRun p = runTimedProcess(argv, options.threads, log);
    r.stages.push_back({name, p.wallSeconds});
    r.cpuSeconds += p.cpuSeconds;
    r.peakMb = std::max(r.peakMb, p.peakMb);
    if (p.exitCode != 0) r.status = "exit " + std::to_string(p.exitCode) + " (log in " + log.parent_path().string() + ")";
    return p.exitCode == 0;
  };

  std::vector<std::string> elastix{options.elastix, "-f", (truth.dir / "intraop_t1.nrrd").string(),
                                   "-m", (truth.dir / "preop_t1.nrrd").string()};
  for (const fs::path& p : options.parameterFiles) elastix.insert(elastix.end(), {"-p", fs::absolute(p).string()});
  if (!options.movingMask.empty()) elastix.insert(elastix.end(), {"-mMask", options.movingMask.string()});
  elastix.insert(elastix.end(), {"-out", out.string(), "-threads", threads});
  r.elastixCommand = shellLine(elastix);
  if (!runProgram("elastix", elastix, r.elastixCommand, out / "elastix_stdout.log")) return r;

  const fs::path parameters = out / ("TransformParameters." + std::to_string(options.parameterFiles.size() - 1) + ".txt");
  const std::vector<std::string> transformix{options.transformix, "-def", "all", "-tp", parameters.string(),
                                             "-out", tout.string(), "-threads", threads};
  r.transformixCommand = shellLine(transformix);
  if (!runProgram("transformix", transformix, r.transformixCommand, tout / "transformix_stdout.log")) return r;

  // transformix writes deformationField.<ResultImageFormat>: T(x) − x on the fixed grid, LPS mm.
  try {
    const auto t = Clock::now();
    fs::path def;
    for (const auto& e : fs::directory_iterator(tout))
      if (e.path().stem() == "deformationField") def = e.path();
    if (def.empty()) {
      r.status = "no deformationField in " + tout.string();
      return r;
    }
    r.field = readDisplacementField(def);
    r.readSeconds = secondsSince(t);
    r.metrics = scoreField(truth, r.field, method);
  } catch (const std::exception& e) {  // a bad elastix output is a status, as a failed program is
    r.status = std::string("failed: ") + e.what();
    return r;
  }
  r.ok = true;
  r.status = "done";
  return r;
}

}  // namespace brainshift::bench
