#include "python/metric_keywords.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/input_error.hpp"

namespace py = pybind11;

namespace slamtune::python {
namespace {

std::string kind_of(const py::handle& value) {
  return py::str(py::type::handle_of(value).attr("__name__"));
}

std::string shown(const py::handle& value) {
  return fmt::format("{} ({})", std::string(py::repr(value)), kind_of(value));
}

}  // namespace

MetricKeywords::MetricKeywords(std::string function, const py::kwargs& kwargs,
                               std::vector<std::string> known)
    : function_(std::move(function)) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      std::sort(known.begin(), known.end());
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError(function_, 0,
                       fmt::format("unknown keyword '{}'; the keywords are {}", name, list));
    }
    if (!value.is_none()) given_[key] = value;
  }
}

bool MetricKeywords::given(const std::string& name) const {
  return given_.contains(name);
}

py::object MetricKeywords::value(const std::string& name) const {
  return given(name) ? py::reinterpret_borrow<py::object>(given_[py::str(name)]) : py::object();
}

std::optional<std::string> MetricKeywords::text(const std::string& name) const {
  const py::object v = value(name);
  if (!v) return std::nullopt;
  if (!py::isinstance<py::str>(v))
    throw InputError(name, 0, fmt::format("is {}; give a str", shown(v)));
  return v.cast<std::string>();
}

std::optional<double> MetricKeywords::number(const std::string& name) const {
  const py::object v = value(name);
  if (!v) return std::nullopt;
  // bool is an int in Python; True seconds is a mistake, not 1.0.
  if (py::isinstance<py::bool_>(v) || !py::hasattr(v, "__float__") || py::isinstance<py::str>(v))
    throw InputError(name, 0, fmt::format("is {}; give a number", shown(v)));
  const double number = v.cast<double>();
  if (!std::isfinite(number))
    throw InputError(name, 0, fmt::format("is {}; give a finite number", number));
  return number;
}

std::optional<std::size_t> MetricKeywords::count(const std::string& name,
                                                 std::size_t minimum) const {
  const py::object v = value(name);
  if (!v) return std::nullopt;
  if (py::isinstance<py::bool_>(v) || !py::hasattr(v, "__index__"))
    throw InputError(name, 0, fmt::format("is {}; give a whole number", shown(v)));
  const py::int_ number = py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()));
  if (number < py::int_(minimum))
    throw InputError(name, 0,
                     fmt::format("is {}; give {} or more{}", std::string(py::repr(number)), minimum,
                                 minimum == 1 ? " (or leave it out)" : ""));
  return number.cast<std::size_t>();
}

std::optional<bool> MetricKeywords::flag(const std::string& name) const {
  const py::object v = value(name);
  if (!v) return std::nullopt;
  if (!py::isinstance<py::bool_>(v))
    throw InputError(name, 0, fmt::format("is {}; give True or False", shown(v)));
  return v.cast<bool>();
}

std::optional<std::filesystem::path> MetricKeywords::path(const std::string& name) const {
  const py::object v = value(name);
  if (!v) return std::nullopt;
  if (!py::isinstance<py::str>(v) && !py::hasattr(v, "__fspath__"))
    throw InputError(name, 0,
                     fmt::format("is {}; give a file path (str or os.PathLike)", shown(v)));
  return std::filesystem::path(
      py::str(py::module_::import("os").attr("fspath")(v)).cast<std::string>());
}

}  // namespace slamtune::python
