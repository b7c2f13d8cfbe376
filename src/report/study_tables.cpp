#include "report/study_tables.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace slamtune::report {

namespace {

Cell optional_number(const std::optional<double>& v) {
  return v ? Cell{*v} : Cell{std::monostate{}};
}
Cell count(std::size_t n) {
  return Cell{static_cast<std::int64_t>(n)};
}
Cell text(std::string s) {
  return Cell{std::move(s)};
}

}  // namespace

Table baseline_table(const method::BaselineResult& baseline) {
  Table t{"baseline",
          "Default config: reference CI per sequence (failed runs excluded, counted)",
          {"sequence", "runs", "failures", "mean", "std", "half_width", "lower", "upper"},
          {}};
  for (const auto& [name, seq] : baseline.sequences) {
    const auto& s = seq.summary;
    t.add_row({text(name), count(s.interval.runs), count(s.interval.failures), s.interval.mean,
               s.std_sample, s.half_width, s.interval.lower, s.interval.upper});
  }
  return t;
}

Table baseline_runs_table(const method::BaselineResult& baseline) {
  Table t{"baseline_runs",
          "Every run of the default config",
          {"sequence", "repeat", "outcome", "ate_rmse", "wall_seconds", "cause"},
          {}};
  for (const auto& [name, seq] : baseline.sequences) {
    for (const auto& r : seq.runs) {
      t.add_row({text(name), Cell{r.repeat}, text(r.outcome), optional_number(r.ate),
                 r.wall_seconds, text(r.cause)});
    }
  }
  return t;
}

Table sensitivity_table(const method::SensitivityResult& s) {
  Table t{"sensitivity",
          fmt::format("Spearman sensitivity on {} (ranked by |rho|; placebo: {})", s.sequence,
                      s.placebo.empty() ? "none" : s.placebo),
          {"rank", "parameter", "rho", "sign", "p_value", "p_method", "ci_lower", "ci_upper",
           "significant", "selected", "values", "failing_values", "rho_failure_aware",
           "p_failure_aware", "verdict"},
          {}};
  for (const auto& p : s.influences) {
    t.add_row({count(p.rank), text(p.parameter), p.test.rho, Cell{std::int64_t{p.sign()}},
               p.test.p_value, text(to_string(p.test.method)), p.interval.lower, p.interval.upper,
               text(p.significant ? "yes" : "no"),
               text(p.parameter == s.placebo ? "placebo" : (p.selected ? "yes" : "no")),
               count(p.points.size()), count(p.failing_values), p.failure_aware.rho,
               p.failure_aware.p_value, text(p.verdict())});
  }
  return t;
}

Table sensitivity_points_table(const method::SensitivityResult& s) {
  Table t{"sensitivity_points",
          "Mean ATE and failure rate per swept value (mean empty: every run failed)",
          {"parameter", "value", "mean_ate", "runs", "failures", "failure_rate"},
          {}};
  for (const auto& p : s.influences) {
    for (const auto& v : p.values) {
      const auto point = std::find_if(p.points.begin(), p.points.end(),
                                      [&](const auto& q) { return q.value == v.value; });
      t.add_row({text(p.parameter), v.value,
                 point == p.points.end() ? Cell{std::monostate{}} : Cell{point->mean_ate},
                 count(v.runs - v.failures), count(v.failures), v.failure_rate()});
    }
  }
  return t;
}

namespace {

Table train_table_head(const method::TrainResult& train) {
  return {"train_" + train.name,
          fmt::format("Training '{}' ({}) on {}", train.name, train.optimizer,
                      fmt::join(train.sequences, ", ")),
          {"trial", "group", "stage", "confirms", "frames_fraction", "repeats", "objective", "runs",
           "run_seconds", "failure", "config"},
          {}};
}

// Cells made in place (not copied out of an initializer list): a train step's table is made a
// row at a time for every trial, a million in a big step.
void train_row(const method::TrainTrialView& trial, std::vector<Cell>& row) {
  row.clear();
  row.emplace_back(trial.optimizer_id);
  row.emplace_back(std::int64_t{trial.group});
  row.emplace_back(std::int64_t{trial.stage});
  row.emplace_back(std::in_place_type<std::string>, trial.confirms ? "yes" : "no");
  row.emplace_back(trial.frames_fraction);
  row.emplace_back(trial.repeats);
  row.push_back(optional_number(trial.objective));
  row.push_back(count(trial.runs));
  row.emplace_back(trial.run_seconds);
  row.emplace_back(std::in_place_type<std::string>, trial.failure);
  row.emplace_back(config_key(trial.config));
}

}  // namespace

Table train_table(const method::TrainResult& train) {
  Table t = train_table_head(train);
  t.generated = train.trials.size();
  t.generate = [&train](std::size_t i, std::vector<Cell>& row) { train_row(train.trials[i], row); };
  return t;
}

Table best_trials_table(const method::TrainResult& train, std::size_t count) {
  std::vector<std::size_t> order(train.trials.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto better = [&](std::size_t a, std::size_t b) {
    const auto& x = train.trials[a].objective;
    const auto& y = train.trials[b].objective;
    if (x && y) return *x < *y || (*x == *y && a < b);
    if (x || y) return x.has_value();
    return a < b;
  };
  count = std::min(count, order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(count), order.end(),
                    better);
  Table t = train_table_head(train);
  for (std::size_t k = 0; k < count; ++k) {
    std::vector<Cell> row;
    train_row(train.trials[order[k]], row);
    t.add_row(std::move(row));
  }
  return t;
}

Table incumbents_table(const method::TrainResult& train) {
  Table t{"train_" + train.name + "_incumbents",
          fmt::format("Incumbent of '{}' ({}) whenever it changed: lowest mean over a config's "
                      "runs",
                      train.name, train.optimizer),
          {"runs", "trials", "mean", "config_runs", "config"},
          {}};
  for (const auto& p : train.incumbents) {
    t.add_row(
        {count(p.runs), count(p.trials), p.mean, Cell{p.config_runs}, text(config_key(p.config))});
  }
  return t;
}

Table importance_table(const analysis::StepImportance& importance) {
  const auto describe = [](const analysis::VarianceShares& shares) {
    return shares.decomposed() ? shares.response : "not decomposed (" + shares.unavailable + ")";
  };
  Table t{
      "importance_" + importance.step,
      fmt::format("Importance with interactions (fANOVA) of '{}': fraction of the variance, "
                  "mean and std over trees; ATE: {}; failures: {}",
                  importance.step, describe(importance.ate), describe(importance.failure)),
      {"effect", "parameter", "with", "ate_fraction", "ate_std", "failure_fraction", "failure_std"},
      {}};
  // Effects sit at the same positions in both shares (the step's parameter and pair order).
  const auto cells = [](const std::vector<analysis::EffectShare>& effects, std::size_t at) {
    if (at >= effects.size()) return std::pair{Cell{}, Cell{}};
    return std::pair{Cell{effects[at].fraction.mean}, Cell{effects[at].fraction.std}};
  };
  const auto& lead = importance.ate.decomposed() ? importance.ate : importance.failure;
  const auto add = [&](const char* kind, const std::vector<analysis::EffectShare>& lead_effects,
                       const std::vector<analysis::EffectShare>& ate,
                       const std::vector<analysis::EffectShare>& failure) {
    for (const auto* e : analysis::largest_first(lead_effects)) {
      const auto at = static_cast<std::size_t>(e - lead_effects.data());
      const auto [ate_mean, ate_std] = cells(ate, at);
      const auto [failure_mean, failure_std] = cells(failure, at);
      t.add_row({text(kind), text(e->parameter), text(e->with), ate_mean, ate_std, failure_mean,
                 failure_std});
    }
  };
  add("main", lead.main_effects, importance.ate.main_effects, importance.failure.main_effects);
  add("interaction", lead.interactions, importance.ate.interactions,
      importance.failure.interactions);
  return t;
}

Table selection_table(const std::vector<method::SelectedConfig>& selection) {
  Table t{"selection",
          "Selected configs (thesis eq. 4.1: training ATE <= l_d, no failed run)",
          {"rank", "from", "trial", "objective", "passed_eq_4_1", "config"},
          {}};
  for (std::size_t i = 0; i < selection.size(); ++i) {
    const auto& s = selection[i];
    t.add_row({count(i + 1), text(s.from), Cell{s.optimizer_id}, s.objective,
               text(s.passed ? "yes" : "no (fallback: best)"), text(s.key)});
  }
  return t;
}

namespace {

// The trade-off race (issue 34): per candidate its accuracy verdict within the margin, its
// speed state and speed-up, and each sequence's error ratio.
Table trade_off_table(const method::ValidationResult& validation) {
  const auto& race = *validation.trade_off;
  std::vector<std::string> columns = {"from",         "trial",        "state",
                                      "look",         "runs",         "failures",
                                      "accuracy",     "error_ratio",  "p_holm_not_worse",
                                      "speed",        "speedup",      "speedup_low",
                                      "speedup_high", "p_holm_faster"};
  for (const auto& sequence : validation.sequences)
    columns.push_back(fmt::format("{}_error_ratio", sequence));
  columns.push_back("config");
  Table t{validation.name,
          fmt::format("Trade-off race on {} against the default (the sequence is the unit): a "
                      "survivor is as accurate within {:g} % or better, and faster, each with "
                      "Holm-adjusted p < {:.3g}",
                      fmt::join(validation.sequences, ", "), 100.0 * race.margin, race.threshold),
          columns,
          {}};
  for (std::size_t i = 0; i < validation.candidates.size(); ++i) {
    const auto& c = validation.candidates[i].config;
    const auto& r = race.candidates[i];
    // Cell by cell (an initializer list of variants trips GCC 12's -Wmaybe-uninitialized).
    std::vector<Cell> row;
    row.push_back(text(c.from));
    row.emplace_back(c.optimizer_id);
    row.push_back(text(method::to_string(r.state)));
    row.push_back(count(r.decided_at_look));
    row.push_back(count(r.runs));
    row.push_back(count(r.failures));
    row.push_back(text(method::to_string(r.accuracy)));
    row.emplace_back(std::exp(-r.mean_log_ratio));
    row.emplace_back(r.p_holm_not_worse);
    row.push_back(text(method::to_string(r.speed)));
    for (const double method::Speedup::*field :
         {&method::Speedup::speedup, &method::Speedup::lower, &method::Speedup::upper}) {
      row.push_back(r.speedup ? Cell{(*r.speedup).*field} : Cell{std::monostate{}});
    }
    row.emplace_back(r.p_holm_faster);
    for (std::size_t s = 0; s < validation.sequences.size(); ++s) {
      const bool known =
          s < r.sequence_log_ratios.size() && std::isfinite(r.sequence_log_ratios[s]);
      row.emplace_back(known ? Cell{std::exp(-r.sequence_log_ratios[s])} : Cell{std::monostate{}});
    }
    row.push_back(text(c.key));
    t.add_row(std::move(row));
  }
  return t;
}

}  // namespace

Table validation_table(const method::ValidationResult& validation) {
  if (validation.trade_off) return trade_off_table(validation);
  std::vector<std::string> columns = {"from",
                                      "trial",
                                      "state",
                                      "look",
                                      "sequences",
                                      "runs",
                                      "deterministic_sequences",
                                      "failures",
                                      "w_plus",
                                      "p_value",
                                      "p_holm",
                                      "error_reduction_percent"};
  // Each validation sequence's own reduction: the observations the test counts.
  for (const auto& sequence : validation.sequences)
    columns.push_back(fmt::format("{}_reduction_percent", sequence));
  columns.push_back("config");
  Table t{validation.name,
          fmt::format("Validation race on {} against the default (the sequence is the unit: per "
                      "sequence the mean log ratio over its seeds, Wilcoxon signed-rank across "
                      "the {} sequences; survivor: Holm-adjusted p < {:.3g})",
                      fmt::join(validation.sequences, ", "), validation.sequences.size(),
                      validation.race.threshold),
          columns,
          {}};
  for (std::size_t i = 0; i < validation.candidates.size(); ++i) {
    const auto& c = validation.candidates[i].config;
    const auto& race = validation.race.candidates[i];
    std::vector<Cell> row = {text(c.from),
                             Cell{c.optimizer_id},
                             text(method::to_string(race.state)),
                             count(race.decided_at_look),
                             count(race.sequence_log_ratios.size()),
                             count(race.runs),
                             count(race.deterministic_sequences),
                             count(race.failures),
                             race.test.w_plus,
                             race.test.p_greater,
                             race.p_holm,
                             race.reduction_percent};
    for (std::size_t s = 0; s < validation.sequences.size(); ++s) {
      const bool known =
          s < race.sequence_log_ratios.size() && std::isfinite(race.sequence_log_ratios[s]);
      row.emplace_back(known ? Cell{100.0 * (1.0 - std::exp(-race.sequence_log_ratios[s]))}
                             : Cell{std::monostate{}});
    }
    row.push_back(text(c.key));
    t.add_row(std::move(row));
  }
  return t;
}

Table ablation_table(const method::AblationResult& ablation) {
  Table t{ablation.name,
          fmt::format("Ablation path from the default on {} (gain: error reduction against the "
                      "previous stage, paired runs; passenger: Holm-adjusted p >= alpha)",
                      fmt::join(ablation.sequences, ", ")),
          {"stage", "parameter", "value", "tried", "mean_ate", "gain_percent", "ci_lower_percent",
           "ci_upper_percent", "p_value", "p_holm", "passenger"},
          {}};
  if (!ablation.path) return t;
  const auto& path = *ablation.path;
  t.add_row({count(0), text("(default)"), text(""), count(0), path.source_mean_ate,
             Cell{std::monostate{}}, Cell{std::monostate{}}, Cell{std::monostate{}},
             Cell{std::monostate{}}, Cell{std::monostate{}}, text("")});
  for (std::size_t i = 0; i < path.stages.size(); ++i) {
    const auto& s = path.stages[i];
    t.add_row({count(i + 1), text(s.parameter), text(slamtune::to_string(s.value)),
               count(s.candidates), s.mean_ate,
               s.gain ? Cell{s.gain->reduction_percent} : Cell{std::monostate{}},
               s.gain ? Cell{s.gain->lower_percent} : Cell{std::monostate{}},
               s.gain ? Cell{s.gain->upper_percent} : Cell{std::monostate{}},
               s.gain ? Cell{s.gain->p_value} : Cell{std::monostate{}}, s.p_holm,
               text(s.passenger ? "yes" : "no")});
  }
  return t;
}

Table rates_table(const method::TestResult& test) {
  Table t{
      test.name + "_rates",
      fmt::format("Rates on the test set of '{}' ({} run{} per sequence), % of sequences",
                  test.name, test.repeats, test.repeats == 1 ? "" : "s"),
      {"candidate", "optimal_Do", "proximal_Dp", "under_Du", "success_Ds", "failure_Df", "config"},
      {}};
  for (const auto& c : test.candidates) {
    const auto& r = c.score.rates;
    t.add_row({text(c.score.name), r.optimal, r.proximal, r.under_performing, r.success, r.failure,
               text(c.config.key)});
  }
  return t;
}

Table error_reduction_table(const method::TestResult& test) {
  Table t{test.name + "_error_reduction",
          "Error reduction % = 100 (x_d - x_c) / x_d; 0.00 inside the default CI; empty: failed",
          {"candidate"},
          {}};
  for (const auto& ref : test.references) t.columns.push_back(ref.sequence);
  for (const auto& c : test.candidates) {
    std::vector<Cell> row = {text(c.score.name)};
    for (const auto& e : c.score.error_reductions) row.push_back(optional_number(e));
    t.add_row(std::move(row));
  }
  return t;
}

Table test_runs_table(const method::TestResult& test) {
  Table t{test.name + "_runs",
          "Per candidate and sequence: ATE (or mean and CI), verdict, Welch p against the default",
          {"candidate", "sequence", "runs", "failures", "ate_or_mean", "lower", "upper",
           "default_lower", "default_upper", "verdict", "welch_p"},
          {}};
  for (const auto& c : test.candidates) {
    for (std::size_t s = 0; s < test.references.size(); ++s) {
      const auto& m = c.score.measurements[s];
      const auto& ref = test.references[s];
      t.add_row({text(c.score.name), text(ref.sequence), count(c.runs[s]), count(c.failures[s]),
                 m.failed() ? Cell{} : Cell{m.value}, m.failed() ? Cell{} : Cell{m.lower},
                 m.failed() ? Cell{} : Cell{m.upper}, ref.lower, ref.upper,
                 text(method::to_string(c.score.verdicts[s])), optional_number(c.welch_p[s])});
    }
  }
  return t;
}

std::vector<Table> study_tables(const method::StudyResults& results) {
  std::vector<Table> tables;
  if (results.baseline) {
    tables.push_back(baseline_table(*results.baseline));
    tables.push_back(baseline_runs_table(*results.baseline));
  }
  if (results.sensitivity) {
    tables.push_back(sensitivity_table(*results.sensitivity));
    tables.push_back(sensitivity_points_table(*results.sensitivity));
  }
  for (const auto& train : results.trains) {
    tables.push_back(train_table(train));
    tables.push_back(incumbents_table(train));
    const auto importance = method::train_step_importance(train);
    if (importance.ate.decomposed() || importance.failure.decomposed()) {
      tables.push_back(importance_table(importance));
    }
  }
  if (results.selection) tables.push_back(selection_table(*results.selection));
  for (const auto& validation : results.validations) tables.push_back(validation_table(validation));
  for (const auto& ablation : results.ablations) tables.push_back(ablation_table(ablation));
  for (const auto& test : results.tests) {
    tables.push_back(rates_table(test));
    tables.push_back(error_reduction_table(test));
    tables.push_back(test_runs_table(test));
  }
  return tables;
}

}  // namespace slamtune::report
