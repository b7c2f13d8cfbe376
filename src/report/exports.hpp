#pragma once
// Writing tables out: one CSV file per table, one XLSX workbook with a sheet per table (as the
// thesis exported each step to Excel), or one JSON document. Errors name the file.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "report/table.hpp"

namespace slamtune::report {

// DIR/<table.name>.csv for each table (DIR is created). Returns the paths written.
std::vector<std::string> write_csv_tables(const std::vector<Table>& tables, const std::string& dir);
std::string csv_text(const Table& table);

// One workbook, one sheet per table (sheet names cut to Excel's 31 characters, made unique),
// a bold header row frozen at the top. Numbers stay numbers, so Excel can chart them.
void write_xlsx(const std::vector<Table>& tables, const std::string& path);

// {"tables": [{"name", "title", "columns", "rows": [[...]]}]}; empty cells are null.
nlohmann::json tables_json(const std::vector<Table>& tables);
void write_json(const nlohmann::json& document, const std::string& path);

}  // namespace slamtune::report
