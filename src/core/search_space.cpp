#include "core/search_space.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/parse_number.hpp"
#include "core/random_draw.hpp"

namespace slamtune {
namespace {

// 12 significant digits: exact for every value a person would type, and it removes the
// accumulated binary error of lo + i*step (0.5750000000000001 -> 0.575).
double clean_decimal(double value) {
  const auto parsed = parse_double(fmt::format("{:.12g}", value));
  return parsed ? *parsed : value;
}

bool numeric_type(ParamType type) {
  return type == ParamType::kInt || type == ParamType::kFloat;
}

std::string describe(const ParamValue& value) {
  return to_string(value);
}

bool has_type(const ParamValue& value, ParamType type) {
  switch (type) {
    case ParamType::kInt:
      return std::holds_alternative<std::int64_t>(value);
    case ParamType::kFloat:
      return std::holds_alternative<double>(value);
    case ParamType::kBool:
      return std::holds_alternative<bool>(value);
    case ParamType::kCategorical:
      return std::holds_alternative<std::string>(value);
  }
  return false;
}

double to_scale(double x, bool log) {
  return log ? std::log(x) : x;
}

std::uint64_t saturating_multiply(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) {
    return std::numeric_limits<std::uint64_t>::max();
  }
  return a * b;
}

}  // namespace

std::string_view to_string(ParamType type) {
  switch (type) {
    case ParamType::kInt:
      return "int";
    case ParamType::kFloat:
      return "float";
    case ParamType::kBool:
      return "bool";
    case ParamType::kCategorical:
      return "categorical";
  }
  return "?";
}

std::optional<ParamType> param_type_from_string(std::string_view text) {
  if (text == "int") return ParamType::kInt;
  if (text == "float") return ParamType::kFloat;
  if (text == "bool") return ParamType::kBool;
  if (text == "categorical") return ParamType::kCategorical;
  return std::nullopt;
}

std::vector<ParamValue> evenly_spaced_values(ParamType type, double min, double max, int points,
                                             bool log) {
  if (!numeric_type(type)) throw std::invalid_argument("evenly spaced values need int or float");
  if (!(min < max)) {
    throw std::invalid_argument(fmt::format("empty range: min {} must be below max {}", min, max));
  }
  if (points < 2) throw std::invalid_argument(fmt::format("points {} must be >= 2", points));
  if (log && min <= 0.0) {
    throw std::invalid_argument(fmt::format("a log-scaled range needs min > 0, got {}", min));
  }
  std::vector<ParamValue> values;
  const double lo = to_scale(min, log);
  const double hi = to_scale(max, log);
  for (int i = 0; i < points; ++i) {
    // Ends are exact; inner points from the fraction, not by accumulating a step.
    double x = i == 0            ? min
               : i == points - 1 ? max
                                 : clean_decimal(log ? std::exp(lo + (hi - lo) * i / (points - 1))
                                                     : lo + (hi - lo) * i / (points - 1));
    if (type == ParamType::kInt) {
      const auto rounded = static_cast<std::int64_t>(std::llround(x));
      if (!values.empty() && std::get<std::int64_t>(values.back()) == rounded) continue;
      values.emplace_back(rounded);
    } else {
      values.emplace_back(x);
    }
  }
  return values;
}

std::vector<ParamValue> thesis_values(ParamType type, double lambda, int points) {
  if (lambda == 0.0) {
    throw std::invalid_argument(
        "the thesis rule [default/2, 2*default] is empty for a default of 0: give min and max");
  }
  const double a = lambda / 2.0;
  const double b = 2.0 * lambda;
  return evenly_spaced_values(type, std::min(a, b), std::max(a, b), points);
}

// ---------------------------------------------------------------------------------------------
// Parameter

Parameter Parameter::range(std::string name, ParamType type, double min, double max, bool log,
                           std::optional<ParamValue> default_value, int grid_points) {
  if (!numeric_type(type)) {
    throw std::invalid_argument(
        fmt::format("a range needs type int or float, not {}", slamtune::to_string(type)));
  }
  if (!std::isfinite(min) || !std::isfinite(max) || !(min < max)) {
    throw std::invalid_argument(fmt::format("empty range: min {} must be below max {}", min, max));
  }
  if (type == ParamType::kInt && (min != std::floor(min) || max != std::floor(max))) {
    throw std::invalid_argument(
        fmt::format("an int range needs whole bounds, got [{}, {}]", min, max));
  }
  if (log && min <= 0.0) {
    throw std::invalid_argument(fmt::format("a log-scaled range needs min > 0, got {}", min));
  }
  Parameter p;
  p.name_ = std::move(name);
  p.type_ = type;
  p.min_ = min;
  p.max_ = max;
  p.log_ = log;
  p.grid_points_ = grid_points;
  p.default_ = std::move(default_value);
  p.finish();
  return p;
}

Parameter Parameter::values(std::string name, ParamType type, std::vector<ParamValue> values,
                            std::optional<ParamValue> default_value, bool log) {
  if (values.empty()) throw std::invalid_argument("the list of values is empty");
  for (const auto& v : values) {
    if (!has_type(v, type)) {
      throw std::invalid_argument(
          fmt::format("value {} is not of type {}", describe(v), slamtune::to_string(type)));
    }
    if (const auto* d = std::get_if<double>(&v); d && !std::isfinite(*d)) {
      throw std::invalid_argument(fmt::format("value {} is not finite", *d));
    }
  }
  Parameter p;
  p.name_ = std::move(name);
  p.type_ = type;
  p.log_ = log;
  if (numeric_type(type)) {
    std::sort(values.begin(), values.end(),
              [](const ParamValue& a, const ParamValue& b) { return to_double(a) < to_double(b); });
    p.min_ = to_double(values.front());
    p.max_ = to_double(values.back());
    if (log && p.min_ <= 0.0) {
      throw std::invalid_argument(fmt::format("log scale needs positive values, got {}", p.min_));
    }
  }
  // Sorted, a value listed twice sits next to itself: n log n, where comparing every pair took
  // hours for the million grid points a range may have (found by the search-space fuzz harness).
  std::vector<ParamValue> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
    throw std::invalid_argument(fmt::format("value {} is listed twice", describe(*twice)));
  p.values_ = std::move(values);
  p.default_ = std::move(default_value);
  p.finish();
  return p;
}

Parameter Parameter::boolean(std::string name, std::optional<bool> default_value) {
  std::optional<ParamValue> d;
  if (default_value) d = ParamValue{*default_value};
  return values(std::move(name), ParamType::kBool, {ParamValue{false}, ParamValue{true}}, d);
}

Parameter Parameter::categorical(std::string name, std::vector<std::string> choices,
                                 std::optional<std::string> default_value) {
  std::vector<ParamValue> list(choices.begin(), choices.end());
  std::optional<ParamValue> d;
  if (default_value) d = ParamValue{*default_value};
  return values(std::move(name), ParamType::kCategorical, std::move(list), d);
}

Parameter Parameter::thesis(std::string name, ParamType type, ParamValue default_value,
                            int points) {
  if (!numeric_type(type) || !has_type(default_value, type)) {
    throw std::invalid_argument(fmt::format("the thesis rule needs an int or float default, got {}",
                                            describe(default_value)));
  }
  auto list = thesis_values(type, to_double(default_value), points);
  return values(std::move(name), type, std::move(list), std::move(default_value));
}

void Parameter::finish() {
  if (name_.empty()) throw std::invalid_argument("a parameter needs a name");
  if (default_) {
    // An int default written as 3.0 (or a float default written as 3) is the same number.
    if (type_ == ParamType::kFloat && std::holds_alternative<std::int64_t>(*default_)) {
      default_ = ParamValue{to_double(*default_)};
    }
    if (!has_type(*default_, type_)) {
      throw std::invalid_argument(fmt::format("default {} is not of type {}", describe(*default_),
                                              slamtune::to_string(type_)));
    }
    if (numeric_type(type_) && is_discrete()) {
      // A numeric list need not contain the default: the thesis rule's 21 values around
      // lambda do not include lambda itself (lambda/2 + i*0.075*lambda never equals lambda).
    } else if (numeric_type(type_)) {
      const double d = to_double(*default_);
      if (d < min_ || d > max_) {
        throw std::invalid_argument(
            fmt::format("default {} is outside [{}, {}]", describe(*default_), min_, max_));
      }
    } else if (!index_of(*default_)) {
      throw std::invalid_argument(
          fmt::format("default {} is not one of the values", describe(*default_)));
    }
  }
  if (is_discrete()) {
    grid_values_ = values_;
  } else {
    if (grid_points_ < 2) {
      throw std::invalid_argument(fmt::format("points {} must be >= 2", grid_points_));
    }
    grid_values_ = evenly_spaced_values(type_, min_, max_, grid_points_, log_);
  }
}

std::optional<std::uint64_t> Parameter::cardinality() const {
  if (is_discrete()) return values_.size();
  if (type_ == ParamType::kInt) return static_cast<std::uint64_t>(max_ - min_) + 1;
  return std::nullopt;
}

ParamValue Parameter::value_at(std::uint64_t index) const {
  if (is_discrete()) return values_.at(index);
  if (type_ == ParamType::kInt) {
    return ParamValue{static_cast<std::int64_t>(min_) + static_cast<std::int64_t>(index)};
  }
  throw std::logic_error("value_at on the float range " + name_);
}

ParamValue Parameter::sample(Rng& rng) const {
  if (is_discrete()) return values_[draw_index(rng, values_.size())];
  if (type_ == ParamType::kInt) {
    if (!log_) {
      const auto count = static_cast<std::uint64_t>(max_ - min_) + 1;
      return ParamValue{static_cast<std::int64_t>(min_) +
                        static_cast<std::int64_t>(draw_index(rng, count))};
    }
    // Log-uniform over the integers: each integer owns [k-0.5, k+0.5) in log space.
    const double lo = std::log(min_ - 0.5 > 0 ? min_ - 0.5 : min_ * 0.5);
    const double hi = std::log(max_ + 0.5);
    const double x = std::exp(lo + (hi - lo) * draw_unit(rng));
    return ParamValue{std::clamp<std::int64_t>(std::llround(x), static_cast<std::int64_t>(min_),
                                               static_cast<std::int64_t>(max_))};
  }
  const double lo = to_scale(min_, log_);
  const double hi = to_scale(max_, log_);
  double x = lo + (hi - lo) * draw_unit(rng);
  if (log_) x = std::exp(x);
  return ParamValue{std::clamp(x, min_, max_)};
}

bool Parameter::contains(const ParamValue& value) const {
  if (!has_type(value, type_)) return false;
  if (is_discrete()) return index_of(value).has_value();
  const double x = to_double(value);
  return std::isfinite(x) && x >= min_ && x <= max_;
}

std::optional<std::size_t> Parameter::index_of(const ParamValue& value) const {
  for (std::size_t i = 0; i < values_.size(); ++i) {
    if (values_[i] == value) return i;
  }
  return std::nullopt;
}

double Parameter::to_unit(const ParamValue& value) const {
  if (!numeric_type(type_)) throw std::logic_error("to_unit on the non-numeric " + name_);
  if (max_ == min_) return 0.5;  // a one-value list
  const double lo = to_scale(min_, log_);
  const double hi = to_scale(max_, log_);
  return (to_scale(to_double(value), log_) - lo) / (hi - lo);
}

ParamValue Parameter::from_unit(double unit) const {
  if (!numeric_type(type_)) throw std::logic_error("from_unit on the non-numeric " + name_);
  unit = std::clamp(unit, 0.0, 1.0);
  if (is_discrete()) {
    // Nearest listed value in unit space (values are sorted ascending).
    std::size_t best = 0;
    double best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < values_.size(); ++i) {
      const double d = std::abs(to_unit(values_[i]) - unit);
      if (d < best_distance) {
        best_distance = d;
        best = i;
      }
    }
    return values_[best];
  }
  const double lo = to_scale(min_, log_);
  const double hi = to_scale(max_, log_);
  double x = lo + (hi - lo) * unit;
  if (log_) x = std::exp(x);
  x = std::clamp(x, min_, max_);
  if (type_ == ParamType::kInt) return ParamValue{static_cast<std::int64_t>(std::llround(x))};
  return ParamValue{x};
}

// ---------------------------------------------------------------------------------------------
// SearchSpace

SearchSpace::SearchSpace(std::vector<Parameter> parameters) {
  for (auto& p : parameters) add(std::move(p));
}

void SearchSpace::add(Parameter parameter) {
  if (find(parameter.name())) {
    throw std::invalid_argument("parameter " + parameter.name() + " is defined twice");
  }
  parameters_.push_back(std::move(parameter));
}

const Parameter* SearchSpace::find(std::string_view name) const {
  for (const auto& p : parameters_) {
    if (p.name() == name) return &p;
  }
  return nullptr;
}

std::uint64_t SearchSpace::grid_size() const {
  std::uint64_t size = 1;
  for (const auto& p : parameters_) size = saturating_multiply(size, p.grid_values().size());
  return size;
}

Config SearchSpace::grid_point(std::uint64_t index) const {
  if (index >= grid_size()) throw std::out_of_range("grid point index beyond the grid");
  Config config;
  for (auto it = parameters_.rbegin(); it != parameters_.rend(); ++it) {
    const auto& values = it->grid_values();
    config[it->name()] = values[index % values.size()];
    index /= values.size();
  }
  return config;
}

std::optional<std::uint64_t> SearchSpace::cardinality() const {
  std::uint64_t size = 1;
  for (const auto& p : parameters_) {
    const auto c = p.cardinality();
    if (!c) return std::nullopt;
    size = saturating_multiply(size, *c);
    if (size == std::numeric_limits<std::uint64_t>::max()) return std::nullopt;
  }
  return size;
}

Config SearchSpace::config_at(std::uint64_t index) const {
  Config config;
  for (auto it = parameters_.rbegin(); it != parameters_.rend(); ++it) {
    const auto c = it->cardinality();
    if (!c) throw std::logic_error("config_at on a space with the float range " + it->name());
    config[it->name()] = it->value_at(index % *c);
    index /= *c;
  }
  if (index != 0) throw std::out_of_range("config index beyond the space");
  return config;
}

Config SearchSpace::sample(Rng& rng) const {
  Config config;
  for (const auto& p : parameters_) config[p.name()] = p.sample(rng);
  return config;
}

Config SearchSpace::default_config() const {
  Config config;
  for (const auto& p : parameters_) {
    if (!p.default_value())
      throw std::invalid_argument("parameter " + p.name() + " has no default");
    config[p.name()] = *p.default_value();
  }
  return config;
}

bool SearchSpace::contains(const Config& config) const {
  return check(config).empty();
}

std::string SearchSpace::check(const Config& config) const {
  for (const auto& p : parameters_) {
    const auto it = config.find(p.name());
    if (it == config.end()) return "parameter " + p.name() + " is missing";
    if (!p.contains(it->second)) {
      return fmt::format("{} = {} is not a valid {} value of the space", p.name(),
                         describe(it->second), slamtune::to_string(p.type()));
    }
  }
  for (const auto& [name, value] : config) {
    if (!find(name)) return "parameter " + name + " is not in the space";
  }
  return {};
}

}  // namespace slamtune
