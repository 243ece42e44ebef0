#pragma once
// Pieces of the scene reader that the registration scene shares (same keys, same errors).
#include <map>
#include <string>
#include <vector>

#include "pipeline/json_reader.h"
#include "pipeline/scene.h"

namespace brainshift {

/// One entry of "materials": {"labels": [...], "model": ..., moduli}; docs/scene.md.
SceneMaterial parseSceneMaterial(const nlohmann::json& j, const std::string& where);
/// {"3": 2.0, ...}: a positive number per label, e.g. cell size in mm (empty when the key is
/// absent); `what` names the value in errors.
std::map<Label, double> parseLabelSizes(JsonObject& o, const std::string& key, const std::string& what = "size_mm");
/// [{"centre_lps_mm": [x, y, z], "radius_mm": r, "size_mm": h}, ...] (empty when absent).
std::vector<RefinementBall> parseRefinement(JsonObject& o, const std::string& key);

}  // namespace brainshift
