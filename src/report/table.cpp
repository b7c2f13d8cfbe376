#include "report/table.hpp"

#include <algorithm>

#include <fmt/format.h>

#include <cmath>
#include <iterator>
#include <stdexcept>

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

void append_cell_text(std::string& out, const Cell& cell, int precision) {
  auto to = std::back_inserter(out);
  if (const auto* d = std::get_if<double>(&cell)) {
    if (std::isnan(*d)) {
      out += "nan";
    } else if (precision <= 0) {
      fmt::format_to(to, "{}", *d);  // shortest text that reads back exactly
    } else {
      fmt::format_to(to, "{:.{}g}", *d, precision);
    }
  } else if (const auto* i = std::get_if<std::int64_t>(&cell)) {
    fmt::format_to(to, "{}", *i);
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
