#include "report/markups_io.h"

#include <nlohmann/json.hpp>

#include <cctype>
#include <fstream>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/input_file.h"

namespace brainshift {
namespace {

constexpr const char* kSchema =
    "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/"
    "markups-schema-v1.0.3.json#";

// LPS ↔ RAS: negate x and y (an involution).
Eigen::Vector3d flipXY(const Eigen::Vector3d& p) { return {-p.x(), -p.y(), p.z()}; }

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

PointList readMarkupsJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": not valid JSON (" + e.what() + ")");
  }
  const auto where = [&](const std::string& key) { return path.string() + ": " + key; };
  if (!j.is_object() || !j.contains("markups") || !j["markups"].is_array() || j["markups"].empty())
    throw InputError(where("\"markups\"") + " must be a non-empty array");
  const auto& m = j["markups"][0];
  if (!m.is_object()) throw InputError(where("markups[0]") + " must be an object");
  std::string space = "LPS";  // the schema's default
  if (m.contains("coordinateSystem")) {
    if (!m["coordinateSystem"].is_string()) throw InputError(where("coordinateSystem") + " must be a string");
    space = m["coordinateSystem"].get<std::string>();
  }
  if (space != "LPS" && space != "RAS")
    throw InputError(where("coordinateSystem") + " must be LPS or RAS, found \"" + space + "\"");
  if (m.contains("coordinateUnits") && m["coordinateUnits"].is_string() && m["coordinateUnits"] != "mm")
    throw InputError(where("coordinateUnits") + " must be mm");
  PointList list;
  if (m.contains("name") && m["name"].is_string()) list.name = m["name"];
  if (!m.contains("controlPoints")) return list;
  if (!m["controlPoints"].is_array()) throw InputError(where("controlPoints") + " must be an array");
  for (std::size_t n = 0; n < m["controlPoints"].size(); ++n) {
    const auto& cp = m["controlPoints"][n];
    const std::string key = "controlPoints[" + std::to_string(n) + "]";
    if (!cp.is_object() || !cp.contains("position") || !cp["position"].is_array() || cp["position"].size() != 3)
      throw InputError(where(key + ".position") + " must be an array of 3 numbers");
    MarkupPoint p;
    for (int a = 0; a < 3; ++a) {
      if (!cp["position"][a].is_number()) throw InputError(where(key + ".position") + " must hold numbers");
      p.lps[a] = cp["position"][a].get<double>();
    }
    if (space == "RAS") p.lps = flipXY(p.lps);
    if (cp.contains("label") && cp["label"].is_string()) p.label = cp["label"];
    if (cp.contains("description") && cp["description"].is_string()) p.description = cp["description"];
    list.points.push_back(std::move(p));
  }
  return list;
}

// One CSV line; a cell in double quotes may hold commas, and "" inside it is a quote.
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

// Slicer 4 .fcsv: '#' header lines (version, CoordinateSystem, columns), then
// id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID.
PointList readFcsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  PointList list;
  list.name = path.stem().string();
  bool ras = true;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    line = trim(line);
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto eq = line.find('=');
      if (eq != std::string::npos && lower(line).find("coordinatesystem") != std::string::npos) {
        const std::string v = trim(line.substr(eq + 1));
        if (v == "LPS" || v == "1") ras = false;
        else if (v == "RAS" || v == "0") ras = true;
        else throw InputError(path.string() + ": line " + std::to_string(lineNo) + ": unknown CoordinateSystem \"" + v + "\"");
      }
      continue;
    }
    const auto f = splitCsv(line);
    if (f.size() < 4)
      throw InputError(path.string() + ": line " + std::to_string(lineNo) + ": expected id,x,y,z,...");
    MarkupPoint p;
    for (int a = 0; a < 3; ++a) {
      try {
        std::size_t used = 0;
        p.lps[a] = std::stod(f[1 + a], &used);
        if (trim(f[1 + a].substr(used)) != "") throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        throw InputError(path.string() + ": line " + std::to_string(lineNo) + ": coordinate \"" + f[1 + a] +
                         "\" is not a number");
      }
    }
    if (ras) p.lps = flipXY(p.lps);
    if (f.size() > 11) p.label = f[11];
    if (f.size() > 12) p.description = f[12];
    list.points.push_back(std::move(p));
  }
  return list;
}

}  // namespace

void writeMarkupsJson(const PointList& list, const std::filesystem::path& path, MarkupsSpace space) {
  // Slicer's identity (RAS) point orientation, expressed in the file's system.
  const nlohmann::json orientation = space == MarkupsSpace::RAS
                                         ? nlohmann::json{1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0}
                                         : nlohmann::json{-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0};
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t n = 0; n < list.points.size(); ++n) {
    const auto& p = list.points[n];
    const Eigen::Vector3d x = space == MarkupsSpace::RAS ? flipXY(p.lps) : p.lps;
    points.push_back({{"id", std::to_string(n + 1)},
                      {"label", p.label},
                      {"description", p.description},
                      {"associatedNodeID", ""},
                      {"position", {x.x(), x.y(), x.z()}},
                      {"orientation", orientation},
                      {"selected", true},
                      {"locked", false},
                      {"visibility", true},
                      {"positionStatus", "defined"}});
  }
  const nlohmann::json markup = {{"type", "Fiducial"},
                                 {"name", list.name},
                                 {"coordinateSystem", space == MarkupsSpace::RAS ? "RAS" : "LPS"},
                                 {"coordinateUnits", "mm"},
                                 {"locked", false},
                                 {"fixedNumberOfControlPoints", false},
                                 {"labelFormat", "%N-%d"},
                                 {"lastUsedControlPointNumber", static_cast<int>(list.points.size())},
                                 {"controlPoints", points},
                                 {"measurements", nlohmann::json::array()}};
  const nlohmann::json doc = {{"@schema", kSchema}, {"markups", {markup}}};
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << doc.dump(4) << '\n';
    if (!out) throw OutputError("cannot write markups file " + path.string());
  });
}

PointList readPointList(const std::filesystem::path& path) {
  requireInputFile(path, "point list");
  const std::string name = lower(path.filename().string());
  if (endsWith(name, ".json")) return readMarkupsJson(path);
  if (endsWith(name, ".fcsv")) return readFcsv(path);
  throw InputError(path.string() + ": unknown point list format (expected .mrk.json or .fcsv)");
}

}  // namespace brainshift
