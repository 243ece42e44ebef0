#include "report/markups_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

#include "core/error.h"
#include "report_test_util.h"

namespace brainshift {
namespace {

using nlohmann::json;

PointList samplePoints() {
  return {"landmarks",
          {{"A", {10.5, -20.25, 30.0}, "anterior horn"}, {"B", {-4.0, 7.5, -12.125}, ""}, {"C", {0, 0, 0}, "x"}}};
}

json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

void writeText(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

bool typeMatches(const json& v, const std::string& type) {
  if (type == "string") return v.is_string();
  if (type == "array") return v.is_array();
  if (type == "object") return v.is_object();
  if (type == "boolean") return v.is_boolean();
  if (type == "integer") return v.is_number_integer();
  if (type == "number") return v.is_number();
  return false;
}

// The subset of JSON Schema draft-07 the markups schema uses: type, enum, required,
// properties, items, anyOf, minItems, maxItems. Appends one message per violation.
void validate(const json& v, const json& schema, const std::string& where, std::vector<std::string>& errors) {
  if (schema.contains("anyOf") && schema["anyOf"].size() == 1) {
    validate(v, schema["anyOf"][0], where, errors);  // a single alternative: report its errors
  } else if (schema.contains("anyOf")) {
    bool any = false;
    for (const auto& alt : schema["anyOf"]) {
      std::vector<std::string> e;
      validate(v, alt, where, e);
      any = any || e.empty();
    }
    if (!any) errors.push_back(where + ": matches no anyOf alternative");
  }
  if (schema.contains("type") && !typeMatches(v, schema["type"])) {
    errors.push_back(where + ": expected " + schema["type"].get<std::string>());
    return;
  }
  if (schema.contains("enum") && std::find(schema["enum"].begin(), schema["enum"].end(), v) == schema["enum"].end())
    errors.push_back(where + ": " + v.dump() + " not in enum");
  if (v.is_object()) {
    if (schema.contains("required"))
      for (const auto& key : schema["required"])
        if (!v.contains(key.get<std::string>())) errors.push_back(where + ": missing required " + key.dump());
    if (schema.contains("properties"))
      for (const auto& [key, value] : v.items())
        if (schema["properties"].contains(key)) validate(value, schema["properties"][key], where + "." + key, errors);
  }
  if (v.is_array()) {
    if (schema.contains("minItems") && v.size() < schema["minItems"].get<std::size_t>())
      errors.push_back(where + ": too few items");
    if (schema.contains("maxItems") && v.size() > schema["maxItems"].get<std::size_t>())
      errors.push_back(where + ": too many items");
    if (schema.contains("items"))
      for (std::size_t n = 0; n < v.size(); ++n)
        validate(v[n], schema["items"], where + "[" + std::to_string(n) + "]", errors);
  }
}

// Slicer's markups schema, vendored from the project's shared/slicer/ so that a clean clone
// alone runs the test.
json markupsSchema() {
  return readJson(std::filesystem::path(BRAINSHIFT_SOURCE_DIR) / "tests/data/markups-schema-v1.0.3.json");
}

TEST(MarkupsIo, WrittenFileSatisfiesTheSlicerSchema) {
  const auto dir = test::scratchDir("markups_schema");
  for (auto space : {MarkupsSpace::LPS, MarkupsSpace::RAS}) {
    writeMarkupsJson(samplePoints(), dir / "p.mrk.json", space);
    const auto doc = readJson(dir / "p.mrk.json");
    std::vector<std::string> errors;
    validate(doc, markupsSchema(), "$", errors);
    EXPECT_TRUE(errors.empty()) << errors.front();
    EXPECT_EQ(doc["@schema"],
              "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/"
              "markups-schema-v1.0.3.json#");
    ASSERT_EQ(doc["markups"].size(), 1u);  // one markup per file
    EXPECT_EQ(doc["markups"][0]["type"], "Fiducial");
    EXPECT_EQ(doc["markups"][0]["controlPoints"].size(), 3u);
  }
  EXPECT_EQ(readJson(dir / "p.mrk.json")["markups"][0]["coordinateSystem"], "RAS");
}

TEST(MarkupsIo, SchemaCheckCanFail) {
  // The validator above rejects what the schema forbids, so a pass means something.
  json doc = {{"@schema", "x"},
              {"markups", {{{"type", "Fiducial"}, {"coordinateSystem", "XYZ"},
                            {"controlPoints", {{{"position", {1, 2}}}}}}}}};
  std::vector<std::string> errors;
  validate(doc, markupsSchema(), "$", errors);
  EXPECT_EQ(errors.size(), 2u);  // bad enum, position with 2 items
  errors.clear();
  validate(json{{"markups", json::array()}}, markupsSchema(), "$", errors);
  EXPECT_EQ(errors.size(), 1u);  // missing @schema
}

TEST(MarkupsIo, RoundTripLpsAndRas) {
  const auto dir = test::scratchDir("markups_roundtrip");
  const auto in = samplePoints();
  writeMarkupsJson(in, dir / "lps.mrk.json", MarkupsSpace::LPS);
  writeMarkupsJson(in, dir / "ras.mrk.json", MarkupsSpace::RAS);
  const auto rawLps = readJson(dir / "lps.mrk.json")["markups"][0]["controlPoints"];
  const auto rawRas = readJson(dir / "ras.mrk.json")["markups"][0]["controlPoints"];
  for (std::size_t n = 0; n < in.points.size(); ++n) {
    // In the file: RAS = LPS with x, y negated.
    EXPECT_DOUBLE_EQ(rawRas[n]["position"][0].get<double>(), -rawLps[n]["position"][0].get<double>());
    EXPECT_DOUBLE_EQ(rawRas[n]["position"][1].get<double>(), -rawLps[n]["position"][1].get<double>());
    EXPECT_DOUBLE_EQ(rawRas[n]["position"][2].get<double>(), rawLps[n]["position"][2].get<double>());
  }
  for (const auto* name : {"lps.mrk.json", "ras.mrk.json"}) {
    const auto out = readPointList(dir / name);
    EXPECT_EQ(out.name, "landmarks");
    ASSERT_EQ(out.points.size(), in.points.size());
    for (std::size_t n = 0; n < in.points.size(); ++n) {
      EXPECT_EQ(out.points[n].label, in.points[n].label);
      EXPECT_EQ(out.points[n].description, in.points[n].description);
      EXPECT_LT((out.points[n].lps - in.points[n].lps).norm(), 1e-12) << name;
    }
  }
}

TEST(MarkupsIo, ReadsSlicer4Fcsv) {
  const auto dir = test::scratchDir("markups_fcsv");
  const std::string columns = "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n";
  const std::string rows =
      "vtkMRMLMarkupsFiducialNode_0,10.5,-20,30,0,0,0,1,1,1,0,F-1,first point,vtkMRMLScalarVolumeNode1\n"
      "vtkMRMLMarkupsFiducialNode_1,-1,2,-3,0,0,0,1,1,1,0,F-2,\"near, \"\"left\"\" horn\",\n";
  writeText(dir / "ras.fcsv", "# Markups fiducial file version = 4.11\n# CoordinateSystem = 0\n" + columns + rows);
  writeText(dir / "noheader.fcsv", "# Markups fiducial file version = 4.6\n" + columns + rows);
  writeText(dir / "lps.fcsv", "# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n" + columns + rows);
  writeText(dir / "lps1.fcsv", "# Markups fiducial file version = 4.10\n# CoordinateSystem = 1\n" + columns + rows);
  for (const auto* name : {"ras.fcsv", "noheader.fcsv"}) {
    const auto p = readPointList(dir / name);
    ASSERT_EQ(p.points.size(), 2u) << name;
    EXPECT_EQ(p.points[0].label, "F-1");
    EXPECT_EQ(p.points[0].description, "first point");
    EXPECT_LT((p.points[0].lps - Eigen::Vector3d(-10.5, 20, 30)).norm(), 1e-12) << name;  // RAS → LPS
    EXPECT_LT((p.points[1].lps - Eigen::Vector3d(1, -2, -3)).norm(), 1e-12) << name;
    EXPECT_EQ(p.points[1].description, "near, \"left\" horn");  // quoted cell with a comma
  }
  for (const auto* name : {"lps.fcsv", "lps1.fcsv"}) {
    const auto p = readPointList(dir / name);
    ASSERT_EQ(p.points.size(), 2u) << name;
    EXPECT_LT((p.points[0].lps - Eigen::Vector3d(10.5, -20, 30)).norm(), 1e-12) << name;
    EXPECT_EQ(p.points[1].label, "F-2");
  }
}

TEST(MarkupsIo, BadInputsNameTheFile) {
  const auto dir = test::scratchDir("markups_bad");
  const auto expectInputError = [](const std::filesystem::path& p, const std::string& part) {
    try {
      readPointList(p);
      ADD_FAILURE() << "expected InputError for " << p;
    } catch (const InputError& e) {
      EXPECT_TRUE(test::contains(e.what(), p.string())) << e.what();
      EXPECT_TRUE(test::contains(e.what(), part)) << e.what();
    }
  };
  expectInputError(dir / "missing.mrk.json", "not found");
  writeText(dir / "truncated.mrk.json", "{\"@schema\": \"x\", \"markups\": [");
  expectInputError(dir / "truncated.mrk.json", "JSON");
  writeText(dir / "nomarkups.mrk.json", "{\"@schema\": \"x\"}");
  expectInputError(dir / "nomarkups.mrk.json", "markups");
  writeText(dir / "space.mrk.json", R"({"markups": [{"type": "Fiducial", "coordinateSystem": "XYZ"}]})");
  expectInputError(dir / "space.mrk.json", "coordinateSystem");
  writeText(dir / "pos.mrk.json", R"({"markups": [{"type": "Fiducial", "controlPoints": [{"position": [1, 2]}]}]})");
  expectInputError(dir / "pos.mrk.json", "controlPoints[0].position");
  writeText(dir / "bad.fcsv", "# CoordinateSystem = 0\nid,1,two,3\n");
  expectInputError(dir / "bad.fcsv", "line 2");
  writeText(dir / "points.txt", "1 2 3\n");
  expectInputError(dir / "points.txt", "format");
}

}  // namespace
}  // namespace brainshift
