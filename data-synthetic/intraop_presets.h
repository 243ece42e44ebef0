#pragma once
// Named intraop presets: small (~5 mm), default (~8 mm), large (~15 mm), near (tumour just
// under the craniotomy), deep (tumour far below it).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "intraop_options.h"

namespace brainshift {

/// A preset: intraop options plus, for near/deep, where the preop phantom's tumour goes.
struct IntraopPreset {
  IntraopOptions intraop;                                  ///< craniotomy, motion, model, imaging
  bool placesTumour = false;                               ///< true: use tumourCentre/tumourDiameter for the preop phantom
  Eigen::Vector3d tumourCentre = Eigen::Vector3d::Zero();  ///< LPS, mm (when placesTumour)
  double tumourDiameter = 0;                               ///< mm (when placesTumour)
};

/// "small", "default", "large", "near", "deep".
std::vector<std::string> intraopPresetNames();

/// The named preset. Throws InputError naming 'preset' and listing the valid names.
IntraopPreset intraopPreset(const std::string& name);

}  // namespace brainshift
