#include "method/recommendation.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/input_error.hpp"

namespace slamtune::method {

std::string to_string(TestVerdict verdict) {
  switch (verdict) {
    case TestVerdict::better:
      return "better";
    case TestVerdict::same:
      return "same";
    case TestVerdict::worse:
      return "worse";
  }
  return "?";
}

namespace {

const ValidationResult* find_validation(const StudyResults& results, const std::string& name) {
  for (const auto& v : results.validations) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

// The log ratios log(ATE_default / ATE_candidate) of one test sequence. Runs pair by repeat (the
// same seed); a deterministic side's one run (repeat 0) meets every run of the other side.
std::vector<double> held_out_log_ratios(const std::vector<RunView>& candidate_runs,
                                        bool candidate_deterministic,
                                        const std::vector<RunView>& default_runs,
                                        bool default_deterministic) {
  std::map<std::int64_t, std::optional<double>> default_by_repeat, candidate_by_repeat;
  for (const auto& run : default_runs) default_by_repeat[run.repeat] = run.ate;
  for (const auto& run : candidate_runs) candidate_by_repeat[run.repeat] = run.ate;
  std::vector<std::optional<double>> def, cand;
  if (default_deterministic && !candidate_deterministic) {
    for (const auto& [repeat, ate] : candidate_by_repeat) {
      def.push_back(default_by_repeat.at(0));
      cand.push_back(ate);
    }
  } else if (candidate_deterministic && !default_deterministic) {
    for (const auto& [repeat, ate] : default_by_repeat) {
      def.push_back(ate);
      cand.push_back(candidate_by_repeat.at(0));
    }
  } else {
    for (const auto& [repeat, ate] : candidate_by_repeat) {
      const auto d = default_by_repeat.find(repeat);
      if (d == default_by_repeat.end()) continue;
      def.push_back(d->second);
      cand.push_back(ate);
      if (default_deterministic) break;  // both deterministic: one pair is the observation
    }
  }
  return paired_log_ratios(def, cand);
}

HeldOutSequence held_out(const std::string& sequence, const std::vector<RunView>& candidate_runs,
                         bool candidate_deterministic, const BaselineResult& baseline) {
  HeldOutSequence out;
  out.sequence = sequence;
  std::vector<RunView> default_runs;
  bool default_deterministic = false;
  if (const auto it = baseline.sequences.find(sequence); it != baseline.sequences.end()) {
    default_runs = it->second.runs;
    default_deterministic = it->second.deterministic;
  }
  for (const auto& run : candidate_runs) out.failures += !run.ate;
  const auto d = held_out_log_ratios(candidate_runs, candidate_deterministic, default_runs,
                                     default_deterministic);
  out.pairs = d.size();
  out.deterministic = candidate_deterministic && default_deterministic;
  if (out.deterministic) {
    if (d.size() == 1 && std::isfinite(d.front()))
      out.exact_reduction_percent = 100.0 * (1.0 - std::exp(-d.front()));
  } else {
    out.reduction = paired_reduction(d);
  }
  return out;
}

// The last test step after the race that measured `key` with repeated runs, and its entry.
std::pair<const TestResult*, const TestCandidate*> tested_after(const studyfile::StudyFile& file,
                                                                const StudyResults& results,
                                                                std::size_t validate_index,
                                                                const std::string& key) {
  std::pair<const TestResult*, const TestCandidate*> found{nullptr, nullptr};
  for (std::size_t i = validate_index + 1; i < file.steps.size(); ++i) {
    const auto* test = std::get_if<studyfile::TestStep>(&file.steps[i]);
    if (!test || test->repeats < 2) continue;
    for (const auto& r : results.tests) {
      if (r.name != test->name || r.queued > 0) continue;
      for (const auto& c : r.candidates) {
        if (c.config.key == key && !c.run_views.empty() &&
            std::any_of(c.run_views.begin(), c.run_views.end(),
                        [](const auto& v) { return !v.empty(); })) {
          found = {&r, &c};
        }
      }
    }
  }
  return found;
}

// A config's runs as the trade-off decisions read them, with the speed objective's cost.
void add_finished(FinishedRuns& out, const std::vector<RunView>& runs, ObjectiveMetric speed) {
  for (const auto& run : runs)
    out[{run.sequence, run.repeat}] = {run.ate, run.digest, per_frame_cost(run, speed)};
}

// "As accurate, but faster": the survivor `prefer` ranks first, then the held-out evidence.
Recommendation recommend_trade_off(const studyfile::StudyFile& file, const StudyResults& results,
                                   const ValidationResult& validation, std::size_t validate_index,
                                   Prefer prefer, Recommendation rec) {
  const auto& race = *validation.trade_off;
  const ObjectiveMetric speed = *validation.speed;
  rec.prefer = prefer;
  rec.margin = race.margin;
  rec.speed = speed;
  const auto winners = survivors(validation, prefer);
  if (winners.empty()) {
    std::size_t raced = 0;
    for (const auto& c : race.candidates) raced += c.state != RaceState::not_eligible;
    rec.reason = fmt::format(
        "keep the default: no candidate is shown as accurate within {:g} % (or better) and "
        "faster in {} ({} raced on {}; each claim needs Holm-adjusted p < {:.3g} across the {} "
        "sequences)",
        100.0 * race.margin, studyfile::to_string(speed), raced,
        fmt::join(validation.sequences, ", "), race.threshold, validation.sequences.size());
    return rec;
  }
  rec.candidate = winners.front();
  const auto [test_result, tested] =
      tested_after(file, results, validate_index, rec.candidate->key);
  if (!tested || !results.baseline) {
    rec.use_config = true;
    rec.reason = fmt::format(
        "use the validated config ({} preferred): it is as accurate within {:g} % and faster on "
        "the validation sequences; no test step with repeated runs has measured it on held-out "
        "test sequences yet",
        studyfile::to_string(prefer), 100.0 * race.margin);
    return rec;
  }
  rec.test_step = test_result->name;
  std::vector<std::string> sequences;
  FinishedRuns default_runs, config_runs;
  for (std::size_t s = 0; s < test_result->references.size(); ++s) {
    const auto& sequence = test_result->references[s].sequence;
    sequences.push_back(sequence);
    if (const auto it = results.baseline->sequences.find(sequence);
        it != results.baseline->sequences.end()) {
      add_finished(default_runs, it->second.runs, speed);
    }
    if (s < tested->run_views.size()) add_finished(config_runs, tested->run_views[s], speed);
  }
  rec.trade_off = trade_off_test(sequences, default_runs, config_runs, race.margin, rec.alpha);
  const auto& t = *rec.trade_off;
  if (!t.recommendable) {
    rec.reason = fmt::format(
        "keep the default: the validated candidate {}#{} is not "
        "recommendable on the held-out test sequences of '{}': {}",
        rec.candidate->from, rec.candidate->optimizer_id, rec.test_step, t.reason);
    return rec;
  }
  rec.use_config = true;
  const auto better = std::count_if(t.sequences.begin(), t.sequences.end(), [](const auto& x) {
    return x.verdict == AccuracyVerdict::better;
  });
  rec.reason = fmt::format(
      "use the config ({} preferred): as accurate within {:g} % and faster on the validation "
      "sequences, and on the {} held-out test sequences better on {} and not worse on the "
      "rest{}",
      studyfile::to_string(prefer), 100.0 * race.margin, t.sequences.size(), better,
      t.speedup ? fmt::format(", {:.2f}x faster (95 % CI {:.2f}-{:.2f})", t.speedup->speedup,
                              t.speedup->lower, t.speedup->upper)
                : std::string());
  return rec;
}

}  // namespace

Recommendation recommend(const studyfile::StudyFile& file, const StudyResults& results,
                         double alpha, std::optional<Prefer> prefer) {
  Recommendation rec;
  rec.alpha = alpha;
  std::size_t validate_index = file.steps.size();
  for (std::size_t i = 0; i < file.steps.size(); ++i) {
    if (std::holds_alternative<studyfile::ValidateStep>(file.steps[i])) validate_index = i;
  }
  if (validate_index == file.steps.size()) {
    throw InputError(file.path.string(), 0,
                     "the study has no validate step, so no config has been shown to beat the "
                     "default on sequences the tuning never saw: add '- validate: {sequences: "
                     "[...]}' after the select step (docs/usage/method.md) and run the study "
                     "again with --resume");
  }
  const auto& step = std::get<studyfile::ValidateStep>(file.steps[validate_index]);
  rec.validate_step = step.name;
  const ValidationResult* validation = find_validation(results, step.name);
  if (!validation || !validation->done) {
    throw InputError(
        file.path.string(), step.line,
        fmt::format("the validate step '{}' has not {}: run 'slamtune study run {} "
                    "--resume' (it runs the steps still to do) and ask again",
                    step.name, validation && validation->started() ? "finished" : "run",
                    file.path.string()));
  }
  if (prefer && !validation->trade_off) {
    throw InputError(file.path.string(), step.line,
                     fmt::format("--prefer chooses between configs that trade accuracy for "
                                 "speed, and the validate step '{}' raced on accuracy alone: give "
                                 "the study a speed objective (objectives: [{{metric: ate_rmse}}, "
                                 "{{metric: cpu_seconds_per_frame}}]) or leave --prefer out",
                                 step.name));
  }
  if (validation->trade_off) {
    const Prefer by = prefer.value_or(validation->prefer);
    if (const auto problem = studyfile::prefer_problem(by, *file.objectives); !problem.empty())
      throw InputError(file.path.string(), step.line, problem);
    return recommend_trade_off(file, results, *validation, validate_index, by, rec);
  }
  rec.deterministic = validation->race.deterministic;
  const auto winners = survivors(*validation);
  if (winners.empty()) {
    std::size_t raced = 0;
    for (const auto& c : validation->race.candidates) raced += c.state != RaceState::not_eligible;
    rec.reason = fmt::format(
        "keep the default: no candidate is better with evidence ({} raced on {}; none beat the "
        "default with Holm-adjusted p < {:.3g} across the {} sequences{})",
        raced, fmt::join(step.sequences, ", "), validation->race.threshold, step.sequences.size(),
        rec.deterministic ? "; the target is deterministic: every config's repeats were copies, "
                            "so each sequence is one observation"
                          : "");
    return rec;
  }
  rec.candidate = winners.front();
  // The last test step after the race that measured the winner with repeated runs.
  const auto [test_result, tested] =
      tested_after(file, results, validate_index, rec.candidate->key);
  if (!tested) {
    rec.use_config = true;
    rec.reason =
        "use the validated config: it beat the default on the validation sequences; no test step "
        "with repeated runs has measured it on held-out test sequences yet";
    return rec;
  }
  rec.test_step = test_result->name;
  std::vector<double> p;
  std::vector<std::size_t> noisy;  // the test sequences with noise to test: Holm over these
  for (std::size_t s = 0; s < test_result->references.size(); ++s) {
    const bool deterministic = s < tested->deterministic.size() && tested->deterministic[s];
    rec.test.push_back(held_out(test_result->references[s].sequence, tested->run_views[s],
                                deterministic, *results.baseline));
    if (rec.test.back().deterministic) continue;
    noisy.push_back(s);
    p.push_back(rec.test.back().reduction ? rec.test.back().reduction->p_value : 1.0);
  }
  const auto adjusted = holm_adjust(p);
  for (std::size_t k = 0; k < noisy.size(); ++k) rec.test[noisy[k]].p_holm = adjusted[k];
  bool any_worse = false;
  for (auto& t : rec.test) {
    if (t.failures > 0) {
      t.verdict = TestVerdict::worse;  // a failed run is worse than any ATE
    } else if (t.deterministic && t.exact_reduction_percent) {
      // No noise: the exact value is the verdict.
      const double r = *t.exact_reduction_percent;
      t.verdict = r > 0.0 ? TestVerdict::better : r < 0.0 ? TestVerdict::worse : TestVerdict::same;
    } else if (t.reduction && t.p_holm < alpha) {
      t.verdict = t.reduction->reduction_percent > 0 ? TestVerdict::better : TestVerdict::worse;
    }
    // Higher held-out error than the default, significant or not, is never handed out.
    const auto reduction = t.reduction_percent();
    any_worse = any_worse || t.verdict == TestVerdict::worse || !reduction || *reduction < 0.0;
  }
  if (any_worse) {
    rec.reason = fmt::format(
        "keep the default: the validated candidate {}#{} is worse than the default on a "
        "held-out test sequence of '{}' (or failed there)",
        rec.candidate->from, rec.candidate->optimizer_id, rec.test_step);
    return rec;
  }
  rec.use_config = true;
  const auto better = std::count_if(rec.test.begin(), rec.test.end(),
                                    [](const auto& t) { return t.verdict == TestVerdict::better; });
  const auto exact = std::count_if(rec.test.begin(), rec.test.end(),
                                   [](const auto& t) { return t.deterministic; });
  rec.reason =
      exact == static_cast<std::ptrdiff_t>(rec.test.size())
          ? fmt::format(
                "use the config: it beat the default on the validation sequences, and on the "
                "held-out test sequences, where the target is deterministic (repeats are copies, "
                "so each error is exact), it is better on {} of {} and worse on none",
                better, rec.test.size())
          : fmt::format(
                "use the config: it beat the default on the validation sequences, and on the "
                "held-out test sequences it is better on {} of {} (Holm, alpha {}{}) and worse "
                "on none",
                better, rec.test.size(), alpha,
                exact > 0 ? fmt::format("; exact on the {} deterministic", exact) : "");
  return rec;
}

nlohmann::ordered_json recommendation_json(const Recommendation& rec) {
  nlohmann::ordered_json out;
  out["recommendation"] = rec.use_config ? "config" : "default";
  out["config"] = rec.use_config && rec.candidate ? slamtune::to_json(rec.candidate->config)
                                                  : nlohmann::json::object();
  out["reason"] = rec.reason;
  if (rec.candidate) {
    out["candidate"] = {{"from", rec.candidate->from},
                        {"trial", rec.candidate->optimizer_id},
                        {"config", slamtune::to_json(rec.candidate->config)}};
  }
  // A deterministic target: its repeats were copies in the race and on every test sequence.
  out["deterministic"] =
      rec.deterministic &&
      std::all_of(rec.test.begin(), rec.test.end(), [](const auto& t) { return t.deterministic; });
  out["validate_step"] = rec.validate_step;
  out["test_step"] = rec.test_step;
  nlohmann::ordered_json test = nlohmann::ordered_json::array();
  for (const auto& t : rec.test) {
    nlohmann::ordered_json entry;
    entry["sequence"] = t.sequence;
    entry["deterministic"] = t.deterministic;
    if (t.deterministic) {
      entry["error_reduction_percent"] = t.exact_reduction_percent
                                             ? nlohmann::ordered_json(*t.exact_reduction_percent)
                                             : nlohmann::ordered_json(nullptr);
      entry["ci_percent"] = nullptr;
      entry["p_value"] = nullptr;
    } else if (t.reduction) {
      entry["error_reduction_percent"] = t.reduction->reduction_percent;
      entry["ci_percent"] = {t.reduction->lower_percent, t.reduction->upper_percent};
      entry["p_value"] = t.reduction->p_value;
    } else {
      entry["error_reduction_percent"] = nullptr;
      entry["ci_percent"] = nullptr;
      entry["p_value"] = nullptr;
    }
    entry["p_holm"] =
        t.deterministic ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(t.p_holm);
    entry["pairs"] = t.pairs;
    entry["failures"] = t.failures;
    entry["verdict"] = to_string(t.verdict);
    test.push_back(std::move(entry));
  }
  out["test"] = std::move(test);
  if (rec.prefer) {
    out["prefer"] = studyfile::to_string(*rec.prefer);
    out["margin"] = rec.margin;
    out["speed_metric"] = rec.speed ? studyfile::to_string(*rec.speed) : "";
    out["speedup"] = nullptr;
    out["speedup_ci"] = nullptr;
    if (rec.trade_off) {
      const auto t = trade_off_json(*rec.trade_off, *rec.prefer);
      out["speedup"] = t["speedup"];
      out["speedup_ci"] = t["speedup_ci"];
      out["test"] = t["test"];
    }
  }
  return out;
}

std::vector<std::string> recommendation_lines(const Recommendation& rec) {
  std::vector<std::string> lines;
  if (rec.use_config && rec.candidate) {
    std::string config;
    for (const auto& [key, value] : rec.candidate->config)
      config += fmt::format("{}{}={}", config.empty() ? "" : " ", key, slamtune::to_string(value));
    lines.push_back(fmt::format("Recommendation: use {}#{}: {}", rec.candidate->from,
                                rec.candidate->optimizer_id, config));
  } else {
    lines.push_back("Recommendation: keep the default.");
  }
  lines.push_back(rec.reason);
  if (rec.trade_off) {
    for (const auto& t : rec.trade_off->sequences) {
      lines.push_back(fmt::format(
          "  {}: accuracy {} (error ratio {:.3f}, margin {:g} %), {}, {} pairs", t.sequence,
          to_string(t.verdict), t.error_ratio, 100.0 * rec.margin,
          t.speedup ? fmt::format("{:.2f}x faster (95 % CI {:.2f}-{:.2f})", t.speedup->speedup,
                                  t.speedup->lower, t.speedup->upper)
                    : std::string("speed unknown"),
          t.pairs));
    }
  }
  for (const auto& t : rec.test) {
    if (t.deterministic) {
      lines.push_back(
          t.exact_reduction_percent
              ? fmt::format("  {}: error reduction {:+.1f} % (exact: the target is deterministic "
                            "there, its repeats are copies): {}",
                            t.sequence, *t.exact_reduction_percent, to_string(t.verdict))
              : fmt::format("  {}: no error reduction ({} failed runs): {}", t.sequence, t.failures,
                            to_string(t.verdict)));
      continue;
    }
    lines.push_back(
        t.reduction
            ? fmt::format(
                  "  {}: error reduction {:+.1f} % (95 % CI {:+.1f} .. {:+.1f} %), p {:.3g} "
                  "(Holm {:.3g}), {} pairs: {}",
                  t.sequence, t.reduction->reduction_percent, t.reduction->lower_percent,
                  t.reduction->upper_percent, t.reduction->p_value, t.p_holm, t.pairs,
                  to_string(t.verdict))
            : fmt::format("  {}: no error reduction ({} pairs, {} failed runs): {}", t.sequence,
                          t.pairs, t.failures, to_string(t.verdict)));
  }
  return lines;
}

}  // namespace slamtune::method
