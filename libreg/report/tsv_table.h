#pragma once
// A typed table written as Slicer reads it: `<name>.tsv` plus a `<name>.schema.tsv` sidecar
// whose rows describe the columns (columnName, type, nullValue, longName, description,
// unitLabel, unitCodeValue, unitCodingSchemeDesignator, unitCodeMeaning).
#include <filesystem>
#include <string>
#include <vector>

namespace brainshift {

/// One column's schema row.
struct TableColumn {
  std::string name;         ///< header text (columnName)
  std::string type;         ///< "string", "double", "int" or "bit"
  std::string longName;     ///< human-readable name
  std::string description;  ///< what the column holds
  std::string unit;         ///< unitLabel, e.g. "mm" (empty for none)
};

/// Columns and rows of cells (already formatted; an empty cell is a missing value, read
/// by Slicer as the column's nullValue: nan for double, empty otherwise).
struct Table {
  std::vector<TableColumn> columns;            ///< column schema, in order
  std::vector<std::vector<std::string>> rows;  ///< each row has columns.size() cells
};

/// `report.tsv` → `report.schema.tsv`.
std::filesystem::path schemaPathFor(const std::filesystem::path& tsv);

/// Writes the table and its schema sidecar, each atomically. Tabs and newlines inside
/// cells become spaces. Throws OutputError naming the file (also for ragged rows).
void writeTsvTable(const Table& table, const std::filesystem::path& tsv);

/// Formats a number for a cell: `%.<digits>g`-like, "nan"/"inf" spelled out.
std::string formatCell(double value, int digits = 6);

}  // namespace brainshift
