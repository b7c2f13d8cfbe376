#pragma once
// The keyword arguments of slamtune.ape / rpe / drift: the CLI's options under their Python
// names (`--n-to-align` is n_to_align). Each keyword is converted and checked here; a keyword
// the function does not know, or a value of the wrong kind, is an InputError (a ValueError in
// Python) that names it and says what to give. None counts as not given.

#include <pybind11/pybind11.h>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace slamtune::python {

class MetricKeywords {
 public:
  // `function` names the call in messages; `known` are its keywords.
  MetricKeywords(std::string function, const pybind11::kwargs& kwargs,
                 std::vector<std::string> known);

  std::optional<std::string> text(const std::string& name) const;
  std::optional<double> number(const std::string& name) const;
  // A whole number >= `minimum`.
  std::optional<std::size_t> count(const std::string& name, std::size_t minimum) const;
  std::optional<bool> flag(const std::string& name) const;
  std::optional<std::filesystem::path> path(const std::string& name) const;
  bool given(const std::string& name) const;

 private:
  pybind11::object value(const std::string& name) const;
  std::string function_;
  pybind11::dict given_;
};

}  // namespace slamtune::python
