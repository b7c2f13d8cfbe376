#pragma once
// A table built column by column in C++ and handed to Python as {name: numpy array or list}, in
// the order the columns were first set, for pandas.DataFrame (python/slamtune/study.py). A
// column's dtype follows its values, as pandas would infer it: whole numbers -> int64 (float64
// with NaN where a row has none), numbers -> float64, bools -> bool, text -> str objects (None
// where missing); a mix -> Python objects.

#include <pybind11/pybind11.h>

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace slamtune::python {

// uint64: run seeds, which use all 64 bits.
using Cell = std::variant<std::monostate, bool, std::int64_t, double, std::string, std::uint64_t>;

class ColumnTable {
 public:
  // A new row (every column missing until set); returns its index.
  std::size_t add_row() { return rows_++; }
  void set(const std::string& column, std::size_t row, Cell value);
  // Rows reordered: row i of the result is row order[i] of this table.
  pybind11::dict to_python(const std::vector<std::size_t>& order) const;
  std::size_t rows() const { return rows_; }

 private:
  std::size_t rows_ = 0;
  std::vector<std::string> names_;
  std::map<std::string, std::vector<Cell>> columns_;
};

}  // namespace slamtune::python
