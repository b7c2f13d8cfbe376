#pragma once
// A small CSV reader for the tables users type or export: comma-separated, optional double
// quotes, '#' comment lines and blank lines skipped, fields trimmed. Each row keeps its line
// number so a bad cell is reported as file:line.

#include <cstddef>
#include <string>
#include <vector>

namespace slamtune::method {

struct CsvRow {
  std::size_t line = 0;  // 1-based line in the file
  std::vector<std::string> fields;
};

struct CsvFile {
  std::string path;
  std::vector<CsvRow> rows;  // header included, if the file has one
};

// Throws InputError(path, 0) when the file cannot be opened and (path, line) on an unclosed quote.
CsvFile read_csv(const std::string& path);
CsvFile parse_csv(const std::string& text, const std::string& source);

}  // namespace slamtune::method
