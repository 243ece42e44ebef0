#include "intraop_presets.h"

#include "core/error.h"
#include "phantom.h"

namespace brainshift {

std::vector<std::string> intraopPresetNames() { return {"small", "default", "large", "near", "deep"}; }

IntraopPreset intraopPreset(const std::string& name) {
  IntraopPreset p;
  IntraopOptions& o = p.intraop;
  o.preset = name;
  // Default: 30 mm opening over the default (right frontal) tumour, cortex sinks 8 mm, the
  // brain turns by 0.36° and slides 0.36 mm.
  o.rigid.rotationDeg = Eigen::Vector3d(0.2, 0.0, 0.3);
  o.rigid.translationMm = Eigen::Vector3d(0.3, -0.2, 0.0);
  const Eigen::Vector3d axis = o.craniotomy.direction.normalized();
  if (name == "default") {
  } else if (name == "small") {
    o.craniotomy.radiusMm = 25.0;
    o.craniotomy.depthMm = 5.0;
    o.rigid.rotationDeg *= 0.5;
    o.rigid.translationMm *= 0.5;
  } else if (name == "large") {
    o.craniotomy.radiusMm = 35.0;
    o.craniotomy.depthMm = 15.0;
    o.rigid.rotationDeg = Eigen::Vector3d(0.3, 0.0, 0.4);  // 0.5°
    o.rigid.translationMm = Eigen::Vector3d(0.4, -0.3, 0.0);  // 0.5 mm
  } else if (name == "near") {
    // A 24 mm tumour whose top is ~5 mm under the cortex at the craniotomy centre.
    p.placesTumour = true;
    p.tumourCentre = kPhantomBrainCentre + 57.0 * axis;
    p.tumourDiameter = 24.0;
  } else if (name == "deep") {
    // A 24 mm tumour ~40 mm below the craniotomy centre, lateral to the temporal horn.
    p.placesTumour = true;
    p.tumourCentre = kPhantomBrainCentre + Eigen::Vector3d(-38.0, -25.0, -5.0);
    p.tumourDiameter = 24.0;
  } else {
    std::string names;
    for (const auto& n : intraopPresetNames()) names += (names.empty() ? "" : ", ") + n;
    throw InputError("preset: unknown intraop preset '" + name + "' (valid: " + names + ")");
  }
  return p;
}

}  // namespace brainshift
