#include "report/table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace slamtune::report {

void Table::add_row(std::vector<Cell> row) {
  if (row.size() != columns.size()) {
    throw std::invalid_argument(
        fmt::format("table {}: row of {} cells, {} columns", name, row.size(), columns.size()));
  }
  rows.push_back(std::move(row));
}

std::string cell_text(const Cell& cell, int precision) {
  struct Visitor {
    int precision;
    std::string operator()(std::monostate) const { return {}; }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(double d) const {
      if (std::isnan(d)) return "nan";
      if (precision <= 0) return fmt::format("{}", d);  // shortest text that reads back exactly
      return fmt::format("{:.{}g}", d, precision);
    }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
  };
  return std::visit(Visitor{precision}, cell);
}

}  // namespace slamtune::report
