#include "analysis/importance.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "core/input_error.hpp"
#include "core/random.hpp"

namespace slamtune::analysis {

std::string EffectShare::label() const {
  return is_pair() ? parameter + " x " + with : parameter;
}

double VarianceShares::explained() const {
  double sum = 0.0;
  for (const auto& e : main_effects) sum += e.fraction.mean;
  for (const auto& e : interactions) sum += e.fraction.mean;
  return sum;
}

const EffectShare* VarianceShares::main_effect(const std::string& parameter) const {
  for (const auto& e : main_effects) {
    if (e.parameter == parameter) return &e;
  }
  return nullptr;
}

const EffectShare* VarianceShares::strongest_interaction(const std::string& parameter) const {
  const EffectShare* best = nullptr;
  for (const auto& e : interactions) {
    if (e.parameter != parameter && e.with != parameter) continue;
    if (!best || e.fraction.mean > best->fraction.mean) best = &e;
  }
  return best;
}

double VarianceShares::share_with_interactions(const std::string& parameter) const {
  double sum = 0.0;
  if (const auto* m = main_effect(parameter)) sum += m->fraction.mean;
  for (const auto& e : interactions) {
    if (e.parameter == parameter || e.with == parameter) sum += e.fraction.mean;
  }
  return sum;
}

std::vector<const EffectShare*> largest_first(const std::vector<EffectShare>& effects) {
  std::vector<const EffectShare*> ranked;
  for (const auto& e : effects) ranked.push_back(&e);
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto* a, const auto* b) {
    return a->fraction.mean > b->fraction.mean;
  });
  return ranked;
}

namespace {

// How one parameter's values map onto [0, 1].
struct UnitScale {
  std::string name;
  std::optional<Parameter> parameter;  // the recorded space's, when there is one
  // Without it, from the trials: a numeric range, or the sorted distinct values as categories.
  bool numeric = true;
  double lo = 0.0, hi = 0.0;
  std::vector<ParamValue> categories;

  // The centre of the k-th of n equal cells: every category gets the same measure, and a
  // split between two neighbours falls on a cell boundary.
  static double cell_centre(std::size_t k, std::size_t n) {
    return (static_cast<double>(k) + 0.5) / static_cast<double>(n);
  }

  std::optional<double> unit(const ParamValue& value) const {
    if (parameter) {
      if (parameter->is_numeric()) {
        if (std::holds_alternative<std::string>(value)) return std::nullopt;
        const double x = to_double(value);
        if (parameter->log() && x <= 0.0) return std::nullopt;
        return std::clamp(parameter->to_unit(value), 0.0, 1.0);
      }
      const auto k = parameter->index_of(value);
      if (!k) return std::nullopt;
      return cell_centre(*k, parameter->values().size());
    }
    if (numeric) {
      if (std::holds_alternative<std::string>(value)) return std::nullopt;
      return hi > lo ? std::clamp((to_double(value) - lo) / (hi - lo), 0.0, 1.0) : 0.5;
    }
    const auto at = std::find(categories.begin(), categories.end(), value);
    if (at == categories.end()) return std::nullopt;
    return cell_centre(static_cast<std::size_t>(at - categories.begin()), categories.size());
  }
};

bool is_number(const ParamValue& value) {
  return std::holds_alternative<std::int64_t>(value) || std::holds_alternative<double>(value);
}

// The recorded space's parameters, or every parameter the trials name with its range or
// categories taken from their values.
std::vector<UnitScale> unit_scales(const TrialTable& table,
                                   const std::vector<const TrialRow*>& trials) {
  std::vector<UnitScale> scales;
  if (table.space) {
    for (const auto& p : table.space->parameters()) {
      UnitScale scale;
      scale.name = p.name();
      scale.parameter = p;
      scales.push_back(std::move(scale));
    }
    return scales;
  }
  std::map<std::string, std::vector<ParamValue>> seen;
  for (const auto* trial : trials) {
    for (const auto& [name, value] : *trial->config) seen[name].push_back(value);
  }
  for (auto& [name, values] : seen) {
    UnitScale scale;
    scale.name = name;
    scale.numeric = std::all_of(values.begin(), values.end(), is_number);
    if (scale.numeric) {
      const auto [lo, hi] = std::minmax_element(
          values.begin(), values.end(),
          [](const auto& a, const auto& b) { return to_double(a) < to_double(b); });
      scale.lo = to_double(*lo);
      scale.hi = to_double(*hi);
    } else {
      // Distinct values in a fixed order (by type: bools, ints, floats, strings; then value).
      std::sort(values.begin(), values.end());
      values.erase(std::unique(values.begin(), values.end()), values.end());
      scale.categories = std::move(values);
    }
    scales.push_back(std::move(scale));
  }
  return scales;
}

// Fits the forest to one response over the points and fills `shares` with its decomposition.
void fit_and_decompose(VarianceShares& shares, const std::vector<std::string>& names,
                       const std::vector<double>& points, const std::vector<double>& responses,
                       const ImportanceOptions& options) {
  const std::size_t d = names.size();
  const auto trees = fit_forest_boxes(points, names.size(), responses, options.forest);
  const auto forest = decompose_forest(trees);
  shares.trees = forest.trees;
  if (forest.trees == 0) {
    shares.unavailable = "every trial gave the same value: there is no variance to decompose";
    return;
  }
  for (std::size_t i = 0; i < d; ++i) shares.main_effects.push_back({names[i], "", forest.main[i]});
  for (std::size_t i = 0; i < d; ++i) {
    for (std::size_t j = i + 1; j < d; ++j) {
      shares.interactions.push_back({names[i], names[j], forest.interaction[pair_index(i, j, d)]});
    }
  }
}

// The same over at most options.max_points rows: a random subset of a larger step, the same for
// a given seed, kept in the step's order.
void decompose(VarianceShares& shares, const std::vector<std::string>& names,
               const std::vector<double>& points, const std::vector<double>& responses,
               const ImportanceOptions& options) {
  if (responses.size() <= options.max_points) {
    fit_and_decompose(shares, names, points, responses, options);
    return;
  }
  const std::size_t d = names.size();
  std::vector<std::size_t> rows(responses.size());
  std::iota(rows.begin(), rows.end(), std::size_t{0});
  Rng rng(derive_seed(options.forest.seed, 11));
  std::shuffle(rows.begin(), rows.end(), rng);
  rows.resize(options.max_points);
  std::sort(rows.begin(), rows.end());
  std::vector<double> sample_points, sample_responses;
  sample_points.reserve(rows.size() * d);
  sample_responses.reserve(rows.size());
  for (const auto r : rows) {
    const auto first = points.begin() + static_cast<std::ptrdiff_t>(r * d);
    sample_points.insert(sample_points.end(), first, first + static_cast<std::ptrdiff_t>(d));
    sample_responses.push_back(responses[r]);
  }
  shares.response += fmt::format(" (a random {} of them)", rows.size());
  shares.points = rows.size();
  fit_and_decompose(shares, names, sample_points, sample_responses, options);
}

}  // namespace

StepImportance trial_importance(const TrialTable& table, const ImportanceOptions& options) {
  StepImportance result;
  result.step = table.step;
  result.optimizer = table.optimizer;
  result.recorded_space = table.space != nullptr;

  std::vector<const TrialRow*> finished;
  for (const auto& trial : table.rows) {
    if (!trial.finished) continue;
    // A prefix of the frames gives ATEs that are not comparable with full runs.
    if (!trial.full_fidelity) {
      ++result.left_out;
      continue;
    }
    finished.push_back(&trial);
  }
  const auto scales = unit_scales(table, finished);
  for (const auto& s : scales) result.parameters.push_back(s.name);
  const std::size_t d = scales.size();

  std::vector<double> all_points, success_points, failed_flags, objectives;
  std::vector<double> row(d);
  for (const auto* trial : finished) {
    bool complete = true;
    for (std::size_t i = 0; i < d && complete; ++i) {
      const auto it = trial->config->find(scales[i].name);
      const auto unit = it == trial->config->end() ? std::nullopt : scales[i].unit(it->second);
      if (unit) row[i] = *unit;
      complete = unit.has_value();
    }
    if (!complete) {
      ++result.left_out;
      continue;
    }
    ++result.trials;
    all_points.insert(all_points.end(), row.begin(), row.end());
    failed_flags.push_back(trial->objective ? 0.0 : 1.0);
    if (trial->objective) {
      success_points.insert(success_points.end(), row.begin(), row.end());
      objectives.push_back(*trial->objective);
    } else {
      ++result.failed;
    }
  }

  const std::size_t successes = objectives.size();
  result.log_objective =
      std::all_of(objectives.begin(), objectives.end(), [](double v) { return v > 0.0; });
  result.ate.response =
      fmt::format("{} of the objective of the {} successful trials",
                  result.log_objective ? "log" : "value (an objective <= 0 has no log)", successes);
  result.ate.points = successes;
  result.failure.response =
      fmt::format("whether each of the {} trials failed (1) or not (0)", result.trials);
  result.failure.points = result.trials;
  if (d == 0) {
    result.ate.unavailable = result.failure.unavailable = "the step tuned no parameter";
    return result;
  }
  if (result.trials < options.min_trials) {
    result.ate.unavailable = result.failure.unavailable =
        fmt::format("{} finished full-fidelity trials; at least {} are needed", result.trials,
                    options.min_trials);
    return result;
  }
  if (successes < options.min_trials) {
    result.ate.unavailable =
        fmt::format("{} successful trials; at least {} are needed", successes, options.min_trials);
  } else {
    if (result.log_objective) {
      for (auto& v : objectives) v = std::log(v);
    }
    decompose(result.ate, result.parameters, success_points, objectives, options);
  }
  if (result.failed == 0) {
    result.failure.unavailable = "no trial failed";
  } else if (result.failed == result.trials) {
    result.failure.unavailable = "every trial failed";
  } else {
    decompose(result.failure, result.parameters, all_points, failed_flags, options);
  }
  return result;
}

namespace {

std::string percent(double fraction) {
  return fmt::format("{:.0f} %", 100.0 * fraction);
}

const ParameterInfluence* influence_of(const std::vector<ParameterInfluence>& influences,
                                       const std::string& parameter) {
  for (const auto& influence : influences) {
    if (influence.parameter == parameter) return &influence;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> importance_verdicts(const StepImportance& importance,
                                             const std::vector<ParameterInfluence>& influences) {
  std::vector<std::string> verdicts;
  if (influences.empty()) return verdicts;
  const auto& ate = importance.ate;
  std::size_t compared = 0;
  for (const auto& parameter : importance.parameters) {
    const auto* influence = influence_of(influences, parameter);
    if (!influence) continue;
    ++compared;
    const std::string rho =
        fmt::format("rho {:.2f}, p {:.2g}", influence->test.rho, influence->test.p_value);
    if (ate.decomposed()) {
      const double main = ate.main_effect(parameter)->fraction.mean;
      const auto* pair = ate.strongest_interaction(parameter);
      const double with_pairs = ate.share_with_interactions(parameter);
      if (!influence->significant && main >= kLargeShare) {
        verdicts.push_back(fmt::format(
            "{}: no significant one-at-a-time effect ({}), but its main effect carries {} of the "
            "variance of log ATE over the trained configs: it matters once the other parameters "
            "leave their defaults.",
            parameter, rho, percent(main)));
      } else if (!influence->significant && pair && pair->fraction.mean >= kLargeShare) {
        const auto& other = pair->parameter == parameter ? pair->with : pair->parameter;
        verdicts.push_back(fmt::format(
            "{}: no significant one-at-a-time effect ({}), but it matters through an interaction "
            "with {} ({} of the variance of log ATE): its effect depends on {}, which the sweep "
            "held at its default.",
            parameter, rho, other, percent(pair->fraction.mean), other));
      } else if (influence->significant && with_pairs < kSmallShare) {
        verdicts.push_back(fmt::format(
            "{}: significant one at a time ({}), but under {} of the variance of log ATE over the "
            "trained configs, interactions included ({:.1f} %): where the optimiser searched, its "
            "effect is small next to the others'.",
            parameter, rho, percent(kSmallShare), 100.0 * with_pairs));
      }
    }
    if (importance.failure.decomposed() && influence->failing_values == 0) {
      const double main = importance.failure.main_effect(parameter)->fraction.mean;
      if (main >= kLargeShare) {
        verdicts.push_back(fmt::format(
            "{}: no run failed in its one-at-a-time sweep, but it carries {} of the variance of "
            "which trained configs failed.",
            parameter, percent(main)));
      }
    }
  }
  if (verdicts.empty() && compared > 0 && ate.decomposed()) {
    verdicts.push_back(fmt::format(
        "Spearman and fANOVA agree on the {} swept parameter(s) of '{}': none without a "
        "significant one-at-a-time effect carries {} of the variance, none with one carries "
        "under {}.",
        compared, importance.step, percent(kLargeShare), percent(kSmallShare)));
  }
  return verdicts;
}

namespace {

void share_lines(std::vector<std::string>& lines, const char* title, const VarianceShares& shares,
                 double min_pair_share) {
  if (!shares.decomposed()) {
    lines.push_back(fmt::format("{}: not decomposed: {}", title, shares.unavailable));
    return;
  }
  lines.push_back(
      fmt::format("{}: {}; main effects and pairs explain {:.1f} % of its variance "
                  "({} trees; the rest is higher orders and noise)",
                  title, shares.response, 100.0 * shares.explained(), shares.trees));
  std::vector<const EffectShare*> shown = largest_first(shares.main_effects);
  std::size_t hidden = 0;
  for (const auto* e : largest_first(shares.interactions)) {
    if (e->fraction.mean >= min_pair_share) {
      shown.push_back(e);
    } else {
      ++hidden;
    }
  }
  std::size_t width = std::string("parameter or pair").size();
  for (const auto* e : shown) width = std::max(width, e->label().size());
  lines.push_back(fmt::format("  {:<{}}  fraction     std", "parameter or pair", width));
  for (const auto* e : shown) {
    lines.push_back(fmt::format("  {:<{}}  {:8.4f}  {:6.4f}", e->label(), width, e->fraction.mean,
                                e->fraction.std));
  }
  if (hidden > 0) {
    lines.push_back(fmt::format("  ({} pair(s) below {:.2f} not shown; --json lists every one)",
                                hidden, min_pair_share));
  }
}

nlohmann::ordered_json shares_json(const VarianceShares& shares) {
  nlohmann::ordered_json j;
  j["response"] = shares.response;
  j["points"] = shares.points;
  j["trees"] = shares.trees;
  j["unavailable"] =
      shares.decomposed() ? nlohmann::ordered_json() : nlohmann::ordered_json(shares.unavailable);
  j["explained"] =
      shares.decomposed() ? nlohmann::ordered_json(shares.explained()) : nlohmann::ordered_json();
  j["main_effects"] = nlohmann::ordered_json::array();
  for (const auto* e : largest_first(shares.main_effects)) {
    j["main_effects"].push_back(
        {{"parameter", e->parameter}, {"mean", e->fraction.mean}, {"std", e->fraction.std}});
  }
  j["interactions"] = nlohmann::ordered_json::array();
  for (const auto* e : largest_first(shares.interactions)) {
    j["interactions"].push_back({{"parameters", {e->parameter, e->with}},
                                 {"mean", e->fraction.mean},
                                 {"std", e->fraction.std}});
  }
  return j;
}

}  // namespace

std::vector<std::string> importance_lines(const StepImportance& importance, double min_pair_share) {
  std::vector<std::string> lines;
  lines.push_back(fmt::format(
      "importance of train step '{}' ({}): {} finished full-fidelity trials, {} failed{}; fANOVA "
      "of a random forest, fractions of the variance (mean and std over trees)",
      importance.step, importance.optimizer, importance.trials, importance.failed,
      importance.left_out
          ? fmt::format(", {} left out (lower fidelity or outside the space)", importance.left_out)
          : ""));
  if (!importance.recorded_space) {
    lines.push_back(
        "(the study was stored before the step's space was recorded: bounds and categories come "
        "from the trials' values, on a linear scale)");
  }
  share_lines(lines, "ATE", importance.ate, min_pair_share);
  share_lines(lines, "failures", importance.failure, min_pair_share);
  return lines;
}

nlohmann::ordered_json to_json(const StepImportance& importance) {
  nlohmann::ordered_json j;
  j["step"] = importance.step;
  j["optimizer"] = importance.optimizer;
  j["parameters"] = importance.parameters;
  j["trials"] = importance.trials;
  j["failed"] = importance.failed;
  j["left_out"] = importance.left_out;
  j["space"] = importance.recorded_space ? "recorded" : "inferred from the trials";
  j["ate"] = shares_json(importance.ate);
  j["failure"] = shares_json(importance.failure);
  return j;
}

}  // namespace slamtune::analysis
