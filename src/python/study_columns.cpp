#include "python/study_columns.hpp"

#include <pybind11/numpy.h>

#include <cmath>
#include <limits>

namespace py = pybind11;

namespace slamtune::python {

void ColumnTable::set(const std::string& column, std::size_t row, Cell value) {
  auto found = columns_.find(column);
  if (found == columns_.end()) {
    names_.push_back(column);
    found = columns_.emplace(column, std::vector<Cell>()).first;
  }
  // Columns grow as rows are set: a column first set at row 90,000 gets its 90,000 missing
  // cells then, and rows never set stay missing.
  if (found->second.size() < rows_) found->second.resize(rows_);
  found->second[row] = std::move(value);
}

namespace {

enum class Kind { empty, boolean, integer, number, text, unsigned_integer, mixed };

Kind kind_of(const std::vector<Cell>& cells, bool& missing) {
  bool any_bool = false, any_int = false, any_double = false, any_text = false,
       any_unsigned = false;
  missing = false;
  for (const Cell& cell : cells) {
    switch (cell.index()) {
      case 0:
        missing = true;
        break;
      case 1:
        any_bool = true;
        break;
      case 2:
        any_int = true;
        break;
      case 3:
        any_double = true;
        break;
      case 4:
        any_text = true;
        break;
      default:
        any_unsigned = true;
        break;
    }
  }
  const int kinds = any_bool + (any_int || any_double) + any_text + any_unsigned;
  if (kinds == 0) return Kind::empty;
  if (kinds > 1) return Kind::mixed;
  if (any_bool) return Kind::boolean;
  if (any_text) return Kind::text;
  if (any_unsigned) return Kind::unsigned_integer;
  return any_double ? Kind::number : Kind::integer;
}

py::object cell_object(const Cell& cell) {
  switch (cell.index()) {
    case 1:
      return py::bool_(std::get<bool>(cell));
    case 2:
      return py::int_(std::get<std::int64_t>(cell));
    case 3:
      return py::float_(std::get<double>(cell));
    case 4:
      return py::str(std::get<std::string>(cell));
    case 5:
      return py::int_(std::get<std::uint64_t>(cell));
    default:
      return py::none();
  }
}

double as_double(const Cell& cell) {
  if (const auto* i = std::get_if<std::int64_t>(&cell)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&cell)) return *d;
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

py::dict ColumnTable::to_python(const std::vector<std::size_t>& order) const {
  py::dict out;
  const auto n = static_cast<py::ssize_t>(order.size());
  for (const auto& name : names_) {
    std::vector<Cell> cells = columns_.at(name);
    cells.resize(rows_);
    bool missing = false;
    const Kind kind = kind_of(cells, missing);
    if (kind == Kind::integer && !missing) {
      py::array_t<std::int64_t> column(n);
      auto* data = column.mutable_data();
      for (py::ssize_t i = 0; i < n; ++i)
        data[i] = std::get<std::int64_t>(cells[order[static_cast<std::size_t>(i)]]);
      out[py::str(name)] = column;
    } else if (kind == Kind::unsigned_integer && !missing) {
      py::array_t<std::uint64_t> column(n);
      auto* data = column.mutable_data();
      for (py::ssize_t i = 0; i < n; ++i)
        data[i] = std::get<std::uint64_t>(cells[order[static_cast<std::size_t>(i)]]);
      out[py::str(name)] = column;
    } else if (kind == Kind::integer || kind == Kind::number || kind == Kind::empty) {
      py::array_t<double> column(n);
      auto* data = column.mutable_data();
      for (py::ssize_t i = 0; i < n; ++i)
        data[i] = as_double(cells[order[static_cast<std::size_t>(i)]]);
      out[py::str(name)] = column;
    } else if (kind == Kind::boolean && !missing) {
      py::array_t<bool> column(n);
      auto* data = column.mutable_data();
      for (py::ssize_t i = 0; i < n; ++i)
        data[i] = std::get<bool>(cells[order[static_cast<std::size_t>(i)]]);
      out[py::str(name)] = column;
    } else {
      py::list column(n);
      for (py::ssize_t i = 0; i < n; ++i)
        column[static_cast<std::size_t>(i)] =
            cell_object(cells[order[static_cast<std::size_t>(i)]]);
      out[py::str(name)] = column;
    }
  }
  return out;
}

}  // namespace slamtune::python
