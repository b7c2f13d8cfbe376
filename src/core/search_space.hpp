#pragma once
// The search space of a study: which parameters an optimiser may change and which values each
// may take. A parameter is either
//   - a finite list of values (explicit `values:`, the thesis rule, a range with `points:` or
//     `step:`, every bool and categorical parameter), or
//   - a numeric range [min, max] (int or float, optionally log-scaled), sampled continuously.
// Grid search and the genetic algorithm need a finite list for every parameter: a range gives
// `grid_points` (default 21) evenly spaced values for them (log spaced when log-scaled).
//
// Construction from a study file's `space:` node or from a target's parameter listing lives in
// search_space_yaml.cpp / parameter_listing.cpp; both report an invalid space as InputError
// naming file:line.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/config.hpp"
#include "core/random.hpp"

namespace YAML {
class Node;
}

namespace slamtune {

struct ParameterListing;  // core/parameter_listing.hpp

enum class ParamType { kInt, kFloat, kBool, kCategorical };

std::string_view to_string(ParamType type);  // "int", "float", "bool", "categorical"
std::optional<ParamType> param_type_from_string(std::string_view text);

// The number of values of the thesis rule (methodology section 2).
inline constexpr int kThesisPoints = 21;

// `points` evenly spaced values from min to max (log spaced when `log`), both ends included.
// Floats are cleaned to 12 significant digits (0.575, not 0.5750000000000001); ints are
// rounded to the nearest integer (halves away from zero) and duplicates dropped. Ascending.
std::vector<ParamValue> evenly_spaced_values(ParamType type, double min, double max, int points,
                                             bool log = false);
// The thesis rule: `points` evenly spaced values on [lambda/2, 2*lambda] (step 0.075*lambda for
// 21 points). A negative lambda gives [2*lambda, lambda/2]. Throws std::invalid_argument for
// lambda == 0 (the range would be empty).
std::vector<ParamValue> thesis_values(ParamType type, double lambda, int points = kThesisPoints);

// One tunable parameter. The factories throw std::invalid_argument with a message saying what
// is wrong (the file readers add file:line and rethrow as InputError).
class Parameter {
 public:
  // Numeric range. `type` is kInt or kFloat; min < max; log needs min > 0.
  static Parameter range(std::string name, ParamType type, double min, double max, bool log = false,
                         std::optional<ParamValue> default_value = {},
                         int grid_points = kThesisPoints);
  // A finite list of values of `type` (numeric lists are sorted ascending; duplicates throw).
  // `log` only affects how models measure distance between numeric values.
  static Parameter values(std::string name, ParamType type, std::vector<ParamValue> values,
                          std::optional<ParamValue> default_value = {}, bool log = false);
  static Parameter boolean(std::string name, std::optional<bool> default_value = {});
  static Parameter categorical(std::string name, std::vector<std::string> choices,
                               std::optional<std::string> default_value = {});
  // The thesis rule around `default_value` (which is also the parameter's default).
  static Parameter thesis(std::string name, ParamType type, ParamValue default_value,
                          int points = kThesisPoints);

  const std::string& name() const { return name_; }
  ParamType type() const { return type_; }
  bool is_numeric() const { return type_ == ParamType::kInt || type_ == ParamType::kFloat; }
  // True for a finite list of values, false for a numeric range.
  bool is_discrete() const { return !values_.empty(); }
  bool log() const { return log_; }
  // Numeric parameters: bounds of the range, or smallest/largest listed value.
  double min() const { return min_; }
  double max() const { return max_; }
  const std::optional<ParamValue>& default_value() const { return default_; }
  // The finite list (empty for a range).
  const std::vector<ParamValue>& values() const { return values_; }
  // The finite list used by grid search and the GA: values(), or grid_points() evenly spaced
  // values across a range.
  const std::vector<ParamValue>& grid_values() const { return grid_values_; }
  int grid_points() const { return grid_points_; }
  // Number of distinct values: list size, max-min+1 for an int range, nullopt for a float range.
  std::optional<std::uint64_t> cardinality() const;
  // The i-th distinct value (i < cardinality()): list order, or min+i for an int range.
  ParamValue value_at(std::uint64_t index) const;

  // Uniform over the values (a list), uniform or log-uniform over the range.
  ParamValue sample(Rng& rng) const;
  // Whether `value` has this parameter's type and lies in its list or range.
  bool contains(const ParamValue& value) const;
  // Index of `value` in values(), or nullopt.
  std::optional<std::size_t> index_of(const ParamValue& value) const;

  // Numeric parameters, for models: the value mapped onto [0, 1] (log space when log-scaled),
  // and back to the nearest valid value (rounded int, nearest listed value).
  double to_unit(const ParamValue& value) const;
  ParamValue from_unit(double unit) const;

 private:
  Parameter() = default;
  void finish();  // validates and fills grid_values_

  std::string name_;
  ParamType type_ = ParamType::kFloat;
  bool log_ = false;
  double min_ = 0.0;
  double max_ = 0.0;
  int grid_points_ = kThesisPoints;
  std::optional<ParamValue> default_;
  std::vector<ParamValue> values_;
  std::vector<ParamValue> grid_values_;
};

// The parameters of a study in the order they were defined (grid order: the first parameter
// varies slowest, the last fastest).
class SearchSpace {
 public:
  SearchSpace() = default;
  explicit SearchSpace(std::vector<Parameter> parameters);  // throws on a duplicate name

  void add(Parameter parameter);  // throws std::invalid_argument on a duplicate name
  const std::vector<Parameter>& parameters() const { return parameters_; }
  std::size_t size() const { return parameters_.size(); }
  bool empty() const { return parameters_.empty(); }
  const Parameter* find(std::string_view name) const;

  // Product of the grid_values() sizes, saturating at UINT64_MAX.
  std::uint64_t grid_size() const;
  // The index-th grid point (mixed radix over grid_values(), last parameter fastest).
  Config grid_point(std::uint64_t index) const;
  // Number of distinct configs, nullopt when infinite (a float range) or above UINT64_MAX.
  std::optional<std::uint64_t> cardinality() const;
  // The index-th distinct config (mixed radix over value_at(), last parameter fastest).
  Config config_at(std::uint64_t index) const;

  Config sample(Rng& rng) const;
  // Every parameter's default; throws std::invalid_argument naming the first without one.
  Config default_config() const;
  // Whether `config` has exactly this space's parameters, each with a valid value.
  bool contains(const Config& config) const;
  // As contains(), but explains the first problem; empty string when valid.
  std::string check(const Config& config) const;

 private:
  std::vector<Parameter> parameters_;
};

// Builds a space from a study file's `space:` mapping, one entry per parameter:
//   NAME: {rule: thesis}                       # 21 values on [default/2, 2*default]
//   NAME: {values: [1, 2, 3]}                  # explicit list
//   NAME: {type: float, min: 0.1, max: 2, log: true}   # continuous range
//   NAME: {type: int, min: 1, max: 9, points: 5}       # range as a list (or step: 2)
//   NAME: {type: categorical, values: [a, b]}  /  NAME: {type: bool}
// Keys: type, default, min, max, log, values, rule, points, step. With a target's `listing`,
// names must be the target's parameters, and type, default, bounds and choices come from it
// unless given; the thesis rule is clipped to the target's bounds. Without a listing, the type
// is inferred from the numbers given when `type:` is absent. Throws InputError(source, line, ...)
// for an empty range, a default outside the bounds, an unknown type, key or parameter.
SearchSpace search_space_from_yaml(const YAML::Node& space, const std::string& source,
                                   const ParameterListing* listing = nullptr);

// A space as JSON and back (search_space_json.cpp), so a study can store the exact space a step
// tuned (after the sensitivity step's top k and dropped values) and read it back without the
// target: [{"name", "type", "log", "min", "max", "values" (lists only), "default",
// "grid_points"}, ...]. The reader throws std::invalid_argument on anything it cannot rebuild.
nlohmann::json to_json(const SearchSpace& space);
SearchSpace search_space_from_json(const nlohmann::json& j);

}  // namespace slamtune
