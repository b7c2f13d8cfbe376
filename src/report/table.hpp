#pragma once
// The one table model every export and the HTML report share: a named table of typed cells.
// Steps turn their results into tables once; CSV, XLSX, JSON and HTML only format them.

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace slamtune::report {

// Empty, text, a real number or a whole number. Empty is how a failed run's missing ATE shows.
using Cell = std::variant<std::monostate, std::string, double, std::int64_t>;

struct Table {
  std::string name;   // file and sheet name: letters, digits, '_' and '-' (e.g. "baseline")
  std::string title;  // a sentence for the report heading
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;  // each as long as columns

  void add_row(std::vector<Cell> row);  // throws std::invalid_argument on a wrong length
};

// Text of a cell as CSV and HTML show it: doubles with up to `precision` significant digits,
// or (precision <= 0) the shortest text that reads back to the same double.
std::string cell_text(const Cell& cell, int precision = 6);

}  // namespace slamtune::report
