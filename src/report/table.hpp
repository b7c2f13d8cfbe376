#pragma once
// The one table model every export and the HTML report share: a named table of typed cells.
// Steps turn their results into tables once; CSV, XLSX, JSON and HTML only format them.

#include <cstdint>
#include <functional>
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
  // A long table (a train step of a million trials) makes its rows on demand instead of holding
  // them: `generated` rows after `rows`, row i written into `row` by `generate(i, row)`.
  // Writers read both through row_count() and for_each_row(), in that order. `generate` may be
  // called from several threads at once for different rows (the CSV writer makes a long table
  // on every core), so it must only read what it shares.
  std::size_t generated = 0;
  std::function<void(std::size_t, std::vector<Cell>& row)> generate{};

  void add_row(std::vector<Cell> row);  // throws std::invalid_argument on a wrong length
  std::size_t row_count() const { return rows.size() + generated; }
  // Throws std::invalid_argument when a generated row has the wrong length.
  void for_each_row(const std::function<void(const std::vector<Cell>&)>& visit) const;
  // Generated rows first..last-1 only, checked the same way.
  void for_each_generated_row(std::size_t first, std::size_t last,
                              const std::function<void(const std::vector<Cell>&)>& visit) const;
};

// Text of a cell as CSV and HTML show it: doubles with up to `precision` significant digits,
// or (precision <= 0) the shortest text that reads back to the same double.
std::string cell_text(const Cell& cell, int precision = 6);
// Appends the same text to `out`, without a string per cell (long tables).
void append_cell_text(std::string& out, const Cell& cell, int precision = 6);

}  // namespace slamtune::report
