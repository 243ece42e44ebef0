#include "intraop_options.h"

#include <cmath>

#include "core/error.h"

namespace brainshift {
namespace {
void require(bool ok, const std::string& option, const std::string& what) {
  if (!ok) throw InputError("IntraopOptions." + option + ": " + what);
}
bool finite(double v) { return std::isfinite(v); }
}  // namespace

void validateIntraopOptions(const IntraopOptions& o) {
  const Craniotomy& c = o.craniotomy;
  require(c.direction.allFinite() && c.direction.norm() > 1e-9, "craniotomy.direction", "must be a finite non-zero vector");
  require(finite(c.radiusMm) && c.radiusMm > 0, "craniotomy.radiusMm", "must be > 0 mm, got " + std::to_string(c.radiusMm));
  require(finite(c.depthMm) && c.depthMm >= 0 && c.depthMm <= 25, "craniotomy.depthMm",
          "must be in [0, 25] mm, got " + std::to_string(c.depthMm));
  require(o.rigid.rotationDeg.allFinite() && o.rigid.rotationDeg.norm() <= 5, "rigid.rotationDeg",
          "must be finite and at most 5 degrees");
  require(o.rigid.translationMm.allFinite() && o.rigid.translationMm.norm() <= 5, "rigid.translationMm",
          "must be finite and at most 5 mm");
  const TruthModelOptions& m = o.model;
  require(finite(m.meshSizeMm) && m.meshSizeMm >= 1 && m.meshSizeMm <= 10, "model.meshSizeMm",
          "must be in [1, 10] mm, got " + std::to_string(m.meshSizeMm));
  for (auto [v, n] : {std::pair{m.parenchymaE, "model.parenchymaE"}, {m.tumourE, "model.tumourE"},
                      {m.ventricleE, "model.ventricleE"}})
    require(finite(v) && v > 0, n, "must be > 0 Pa, got " + std::to_string(v));
  for (auto [v, n] : {std::pair{m.poisson, "model.poisson"}, {m.ventriclePoisson, "model.ventriclePoisson"}})
    require(finite(v) && v > -1 && v < 0.5, n, "must be in (-1, 0.5), got " + std::to_string(v));
  require(finite(m.alpha) && m.alpha != 0, "model.alpha", "must be finite and non-zero");
  require(finite(m.toleranceMm) && m.toleranceMm > 0, "model.toleranceMm", "must be > 0 mm");
  require(m.maxIterations > 0, "model.maxIterations", "must be > 0");
  require(finite(m.brainstemEndMm) && m.brainstemEndMm > 0, "model.brainstemEndMm", "must be > 0 mm");
  require(m.threads >= 0, "model.threads", "must be >= 0");
  const IntraopImagingOptions& im = o.imaging;
  require(im.sliceAxis >= 0 && im.sliceAxis <= 2, "imaging.sliceAxis", "must be 0, 1 or 2");
  require(finite(im.sliceSpacingMm) && im.sliceSpacingMm > 0 && im.sliceSpacingMm <= 20, "imaging.sliceSpacingMm",
          "must be in (0, 20] mm, got " + std::to_string(im.sliceSpacingMm));
  require(im.fovMm.allFinite() && im.fovMm.minCoeff() >= 20, "imaging.fovMm", "every extent must be >= 20 mm");
  require(finite(im.fovShiftMm), "imaging.fovShiftMm", "must be finite");
  require(finite(im.noiseSigma) && im.noiseSigma >= 0, "imaging.noiseSigma", "must be >= 0");
  require(o.landmarkCount >= 1 && o.landmarkCount <= 1000, "landmarkCount", "must be in [1, 1000]");
}

}  // namespace brainshift
