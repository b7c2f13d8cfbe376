#include "report/table.hpp"

#include <algorithm>

#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>

namespace slamtune::report {

void Table::add_row(std::vector<Cell> row) {
  if (row.size() != columns.size()) {
    throw std::invalid_argument(
        fmt::format("table {}: row of {} cells, {} columns", name, row.size(), columns.size()));
  }
  rows.push_back(std::move(row));
}

void Table::for_each_row(const std::function<void(const std::vector<Cell>&)>& visit) const {
  for (const auto& row : rows) visit(row);
  for_each_generated_row(0, generated, visit);
}

void Table::for_each_generated_row(
    std::size_t first, std::size_t last,
    const std::function<void(const std::vector<Cell>&)>& visit) const {
  std::vector<Cell> row;
  for (std::size_t i = first; i < std::min(last, generated); ++i) {
    row.clear();
    generate(i, row);
    if (row.size() != columns.size()) {
      throw std::invalid_argument(fmt::format("table {}: generated row {} of {} cells, {} columns",
                                              name, i, row.size(), columns.size()));
    }
    visit(row);
  }
}

namespace {

// Formats into a buffer on the stack, then appends: fmt's back_inserter into a std::string
// grows the string through a buffer of its own on every call, 7 % of exporting a million-row
// table (perf). A text longer than the buffer (a precision of dozens of digits) goes the slow
// way.
template <class... Args>
void append_formatted(std::string& out, fmt::format_string<Args...> format, Args&&... args) {
  char buffer[64];
  const auto written = fmt::format_to_n(buffer, sizeof buffer, format, args...);
  if (written.size <= sizeof buffer) {
    out.append(buffer, written.size);
  } else {
    fmt::format_to(std::back_inserter(out), format, args...);
  }
}

}  // namespace

void append_cell_text(std::string& out, const Cell& cell, int precision) {
  if (const auto* d = std::get_if<double>(&cell)) {
    if (std::isnan(*d)) {
      out += "nan";
    } else if (precision <= 0) {
      append_formatted(out, "{}", *d);  // shortest text that reads back exactly
    } else {
      append_formatted(out, "{:.{}g}", *d, precision);
    }
  } else if (const auto* i = std::get_if<std::int64_t>(&cell)) {
    append_formatted(out, "{}", *i);
  } else if (const auto* s = std::get_if<std::string>(&cell)) {
    out += *s;
  }
}

std::string cell_text(const Cell& cell, int precision) {
  std::string out;
  append_cell_text(out, cell, precision);
  return out;
}

}  // namespace slamtune::report
