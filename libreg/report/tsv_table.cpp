#include "report/tsv_table.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/atomic_write.h"
#include "core/error.h"

namespace brainshift {
namespace {

std::string clean(std::string s) {
  for (auto& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}

void writeRows(const std::filesystem::path& path, const std::vector<std::vector<std::string>>& rows) {
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    for (const auto& row : rows) {
      for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "\t" : "") << clean(row[c]);
      out << '\n';
    }
    if (!out) throw OutputError("cannot write table " + path.string());
  });
}

}  // namespace

std::filesystem::path schemaPathFor(const std::filesystem::path& tsv) {
  auto p = tsv;
  return p.replace_extension(".schema.tsv");
}

std::string formatCell(double value, int digits) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

void writeTsvTable(const Table& table, const std::filesystem::path& tsv) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header;
  for (const auto& c : table.columns) header.push_back(c.name);
  rows.push_back(header);
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (table.rows[r].size() != table.columns.size())
      throw OutputError(tsv.string() + ": row " + std::to_string(r) + " has " +
                        std::to_string(table.rows[r].size()) + " cells for " +
                        std::to_string(table.columns.size()) + " columns");
    rows.push_back(table.rows[r]);
  }
  std::vector<std::vector<std::string>> schema{{"columnName", "type", "nullValue", "longName", "description",
                                                "unitLabel", "unitCodeValue", "unitCodingSchemeDesignator",
                                                "unitCodeMeaning"}};
  for (const auto& c : table.columns)
    schema.push_back({c.name, c.type, c.type == "double" ? "nan" : "", c.longName, c.description, c.unit, "",
                      "", ""});
  writeRows(tsv, rows);
  writeRows(schemaPathFor(tsv), schema);
}

}  // namespace brainshift
