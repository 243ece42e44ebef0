#include "report/report_tables.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "report/markups_io.h"
#include "report/structure_report.h"
#include "report_test_util.h"

namespace brainshift {
namespace {

using Rows = std::vector<std::vector<std::string>>;

Rows readTsv(const std::filesystem::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in) << p;
  Rows rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::size_t start = 0;
    for (std::size_t tab; (tab = line.find('\t', start)) != std::string::npos; start = tab + 1)
      cells.push_back(line.substr(start, tab - start));
    cells.push_back(line.substr(start));
    rows.push_back(cells);
  }
  return rows;
}

const Eigen::Vector3d kTumour(30.2, -25.1, 14.7), kVentricle(-5.3, 10.4, 4.2);
const Eigen::Vector3d kPredicted(2.5, -1.0, 3.0), kObserved(3.0, -1.5, 2.0);

LabelImage scene(const ImageGeometry& g, const Eigen::Vector3d& shift) {
  LabelImage img = test::ball(g, kTumour + shift, 8, 3);
  test::addBall(img, kVentricle + 0.5 * shift, 6, 2);
  return img;
}

RegistrationReport sampleReport() {
  const auto g = test::obliqueGrid((kTumour + kVentricle) / 2, 64, 15, {1, 1, 1});
  const auto preop = scene(g, Eigen::Vector3d::Zero());
  const auto predicted = scene(g, kPredicted);
  const auto intraop = scene(g, kObserved);
  RegistrationReport r;
  r.caseName = "synthetic";
  r.structures = structureReports(preop, predicted, &intraop, {{3, "tumour"}, {2, "ventricles"}});
  r.landmarks = {{"L1", {1, 2, 3}, {2, 2, 3}, {1.5, 2, 3}, 1.0, 0.5, true}};
  r.maxDisplacementMm = 8.1;
  r.meanDisplacementMm = 2.2;
  r.minJacobian = 0.83;
  r.evidence = "exposed-surface model";
  r.drivenNodes = 412;
  r.modelled = "bi-modular parenchyma, frictionless skull contact";
  r.timings = {{"mesh", 1.5}, {"solve", 2.25}};
  r.figures = {"axial.png"};
  return r;
}

TEST(StructureReport, ShiftsDifferencesAndOverlapFromLabelmaps) {
  const auto r = sampleReport();
  ASSERT_EQ(r.structures.size(), 2u);
  const auto& t = r.structures[0];
  EXPECT_EQ(t.name, "tumour");
  EXPECT_LT((t.preopCog - kTumour).norm(), 0.1);
  EXPECT_LT((t.predictedShift - kPredicted).norm(), 0.1);
  ASSERT_TRUE(t.observedShift && t.shiftError && t.dice && t.hausdorff95Mm);
  EXPECT_LT((*t.observedShift - kObserved).norm(), 0.1);
  EXPECT_LT((*t.shiftError - (kPredicted - kObserved)).norm(), 0.1);
  // Two balls R = 8 mm, |Δ| = 1.22 mm apart: lens formula for Dice, HD ≈ |Δ|.
  const double d = (kPredicted - kObserved).norm(), R = 8;
  EXPECT_NEAR(*t.dice, (4 * R + d) * (2 * R - d) * (2 * R - d) / (16 * R * R * R), 0.02);
  EXPECT_NEAR(*t.hausdorffMaxMm, d, 1.0);
  const auto& v = r.structures[1];
  EXPECT_LT((v.predictedShift - 0.5 * kPredicted).norm(), 0.1);
}

TEST(StructureReport, WithoutIntraopOnlyPredictedAndMissingLabelIsNamed) {
  const auto g = test::axisGrid({-20, -45, -5}, 72);
  const auto preop = scene(g, Eigen::Vector3d::Zero());
  const auto rows = structureReports(preop, preop, nullptr, {{3, "tumour"}});
  EXPECT_FALSE(rows[0].observedShift.has_value());
  EXPECT_FALSE(rows[0].dice.has_value());
  EXPECT_LT(rows[0].predictedShift.norm(), 1e-9);
  LabelImage noTumour = test::ball(g, kVentricle, 6, 2);
  try {
    structureReports(preop, preop, &noTumour, {{3, "tumour"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(test::contains(e.what(), "intraop labelmap")) << e.what();
    EXPECT_TRUE(test::contains(e.what(), "label 3 (tumour)")) << e.what();
  }
}

TEST(ReportTables, TsvAndSchemaSidecarAreConsistent) {
  const auto r = sampleReport();
  const auto dir = test::scratchDir("tables");
  const auto files = writeReport(r, dir, "report");
  for (const auto& f : files.files) EXPECT_TRUE(std::filesystem::is_regular_file(f)) << f;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_FALSE(test::contains(entry.path().filename().string(), ".partial-")) << entry.path();

  for (const auto* name : {"report_structures", "report_landmarks", "report_timings"}) {
    const auto table = readTsv(dir / (std::string(name) + ".tsv"));
    const auto schema = readTsv(dir / (std::string(name) + ".schema.tsv"));
    ASSERT_GE(table.size(), 2u) << name;
    // Sidecar header as in Slicer's table schema example.
    EXPECT_EQ(schema[0], (std::vector<std::string>{"columnName", "type", "nullValue", "longName", "description",
                                                   "unitLabel", "unitCodeValue", "unitCodingSchemeDesignator",
                                                   "unitCodeMeaning"}));
    ASSERT_EQ(schema.size(), table[0].size() + 1) << name << ": one schema row per column";
    for (std::size_t c = 0; c < table[0].size(); ++c) {
      EXPECT_EQ(schema[c + 1][0], table[0][c]) << name;
      const std::string type = schema[c + 1][1];
      EXPECT_TRUE(type == "string" || type == "double" || type == "int" || type == "bit") << type;
      for (std::size_t row = 1; row < table.size(); ++row) {
        ASSERT_EQ(table[row].size(), table[0].size()) << name << " row " << row;
        const std::string& cell = table[row][c];
        if (cell.empty()) continue;
        std::size_t used = 0;
        if (type == "double") {
          EXPECT_NO_THROW((void)std::stod(cell, &used)) << cell;
        } else if (type == "int") {
          EXPECT_NO_THROW((void)std::stoi(cell, &used)) << cell;
        } else if (type == "bit") {
          EXPECT_TRUE(cell == "0" || cell == "1") << cell;
        }
        if (type == "double" || type == "int") {
          EXPECT_EQ(used, cell.size()) << cell;
        }
      }
    }
  }
  // Values: predicted shift in LPS, its RAS twin negated in x and y.
  const auto t = readTsv(dir / "report_structures.tsv");
  const auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(t[0].begin(), t[0].end(), n) - t[0].begin());
  };
  const auto& s = r.structures[0];
  EXPECT_EQ(t[1][col("structure")], "tumour");
  EXPECT_NEAR(std::stod(t[1][col("predicted_shift_L")]), s.predictedShift.x(), 1e-4);
  EXPECT_NEAR(std::stod(t[1][col("predicted_shift_ras_R")]), -s.predictedShift.x(), 1e-4);
  EXPECT_NEAR(std::stod(t[1][col("predicted_shift_ras_A")]), -s.predictedShift.y(), 1e-4);
  EXPECT_NEAR(std::stod(t[1][col("predicted_shift_ras_S")]), s.predictedShift.z(), 1e-4);
  EXPECT_NEAR(std::stod(t[1][col("dice")]), *s.dice, 1e-5);
  const auto timings = readTsv(dir / "report_timings.tsv");
  EXPECT_EQ(timings.back()[0], "total");
  EXPECT_NEAR(std::stod(timings.back()[1]), 3.75, 1e-9);
}

TEST(ReportTables, JsonMarkdownAndCogMarkups) {
  auto r = sampleReport();
  r.structures[1].observedShift.reset();
  r.structures[1].shiftError.reset();
  r.structures[1].observedCog.reset();
  const auto dir = test::scratchDir("report_json");
  writeReport(r, dir, "report");
  std::ifstream in(dir / "report.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["coordinate_system"], "LPS");
  const auto& s = j["structures"][0];
  for (int a = 0; a < 3; ++a) {
    const double lps = s["predicted_shift"][a], ras = s["predicted_shift_ras"][a];
    EXPECT_DOUBLE_EQ(ras, a < 2 ? -lps : lps);
  }
  EXPECT_TRUE(j["structures"][1]["observed_shift"].is_null());
  EXPECT_EQ(j["evidence"]["driven_nodes"], 412);
  EXPECT_DOUBLE_EQ(j["tre"]["max_mm"].get<double>(), 0.5);
  EXPECT_EQ(j["timings"][1]["stage"], "solve");

  std::ifstream mdIn(dir / "report.md");
  std::stringstream md;
  md << mdIn.rdbuf();
  for (const auto* part : {"| tumour | 3 |", "| ventricles | 2 |", "| **total** | **3.75** |", "![axial.png](axial.png)",
                           "exposed-surface model", "412"})
    EXPECT_TRUE(test::contains(md.str(), part)) << part;

  const auto cog = readPointList(dir / "cog_preop.mrk.json");
  ASSERT_EQ(cog.points.size(), 2u);
  EXPECT_EQ(cog.points[0].label, "tumour");
  EXPECT_LT((cog.points[0].lps - r.structures[0].preopCog).norm(), 1e-9);
  EXPECT_EQ(readPointList(dir / "cog_observed.mrk.json").points.size(), 1u);  // ventricles had none
}

TEST(ReportTables, RaggedTableIsAnOutputError) {
  Table t;
  t.columns = {{"a", "string", "", "", ""}, {"b", "double", "", "", ""}};
  t.rows = {{"x"}};
  const auto dir = test::scratchDir("ragged");
  EXPECT_THROW(writeTsvTable(t, dir / "t.tsv"), OutputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "t.tsv"));
}

}  // namespace
}  // namespace brainshift
