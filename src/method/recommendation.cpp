#include "method/recommendation.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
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

// The candidate's runs on `sequence` paired with the default's baseline runs of the same repeat
// (the same seed), in repeat order.
HeldOutSequence held_out(const std::string& sequence, const std::vector<RunView>& candidate_runs,
                         const BaselineResult& baseline) {
  HeldOutSequence out;
  out.sequence = sequence;
  std::map<std::int64_t, std::optional<double>> default_by_repeat;
  if (const auto it = baseline.sequences.find(sequence); it != baseline.sequences.end()) {
    for (const auto& run : it->second.runs) default_by_repeat[run.repeat] = run.ate;
  }
  std::vector<std::optional<double>> def, cand;
  for (const auto& run : candidate_runs) {
    if (!run.ate) ++out.failures;
    const auto d = default_by_repeat.find(run.repeat);
    if (d == default_by_repeat.end()) continue;
    def.push_back(d->second);
    cand.push_back(run.ate);
  }
  out.pairs = def.size();
  out.reduction = paired_reduction(paired_log_ratios(def, cand));
  return out;
}

}  // namespace

Recommendation recommend(const StudyFile& file, const StudyResults& results, double alpha) {
  Recommendation rec;
  rec.alpha = alpha;
  std::size_t validate_index = file.steps.size();
  for (std::size_t i = 0; i < file.steps.size(); ++i) {
    if (std::holds_alternative<ValidateStep>(file.steps[i])) validate_index = i;
  }
  if (validate_index == file.steps.size()) {
    throw InputError(file.path.string(), 0,
                     "the study has no validate step, so no config has been shown to beat the "
                     "default on sequences the tuning never saw: add '- validate: {sequences: "
                     "[...]}' after the select step (docs/usage/method.md) and run the study "
                     "again with --resume");
  }
  const auto& step = std::get<ValidateStep>(file.steps[validate_index]);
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
  const auto winners = survivors(*validation);
  if (winners.empty()) {
    std::size_t raced = 0;
    for (const auto& c : validation->race.candidates) raced += c.state != RaceState::not_eligible;
    rec.reason = fmt::format(
        "keep the default: no candidate is better with evidence ({} raced on {}; none beat the "
        "default with Holm-adjusted p < {:.3g})",
        raced, fmt::join(step.sequences, ", "), validation->race.threshold);
    return rec;
  }
  rec.candidate = winners.front();
  // The last test step after the race that measured the winner with repeated runs.
  const TestCandidate* tested = nullptr;
  const TestResult* test_result = nullptr;
  for (std::size_t i = validate_index + 1; i < file.steps.size(); ++i) {
    const auto* test = std::get_if<TestStep>(&file.steps[i]);
    if (!test || test->repeats < 2) continue;
    for (const auto& r : results.tests) {
      if (r.name != test->name || r.queued > 0) continue;
      for (const auto& c : r.candidates) {
        if (c.config.key == rec.candidate->key && !c.run_views.empty() &&
            std::any_of(c.run_views.begin(), c.run_views.end(),
                        [](const auto& v) { return !v.empty(); })) {
          tested = &c;
          test_result = &r;
        }
      }
    }
  }
  if (!tested) {
    rec.use_config = true;
    rec.reason =
        "use the validated config: it beat the default on the validation sequences; no test step "
        "with repeated runs has measured it on held-out test sequences yet";
    return rec;
  }
  rec.test_step = test_result->name;
  std::vector<double> p;
  for (std::size_t s = 0; s < test_result->references.size(); ++s) {
    rec.test.push_back(
        held_out(test_result->references[s].sequence, tested->run_views[s], *results.baseline));
    p.push_back(rec.test.back().reduction ? rec.test.back().reduction->p_value : 1.0);
  }
  const auto adjusted = holm_adjust(p);
  bool any_worse = false;
  for (std::size_t s = 0; s < rec.test.size(); ++s) {
    auto& t = rec.test[s];
    t.p_holm = adjusted[s];
    if (t.failures > 0) {
      t.verdict = TestVerdict::worse;  // a failed run is worse than any ATE
    } else if (t.reduction && t.p_holm < alpha) {
      t.verdict = t.reduction->reduction_percent > 0 ? TestVerdict::better : TestVerdict::worse;
    }
    // Higher held-out error than the default, significant or not, is never handed out.
    any_worse = any_worse || t.verdict == TestVerdict::worse || !t.reduction ||
                t.reduction->reduction_percent < 0.0;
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
  rec.reason = fmt::format(
      "use the config: it beat the default on the validation sequences, and on the held-out test "
      "sequences it is significantly better on {} of {} (Holm, alpha {}) and worse on none",
      better, rec.test.size(), alpha);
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
  out["validate_step"] = rec.validate_step;
  out["test_step"] = rec.test_step;
  nlohmann::ordered_json test = nlohmann::ordered_json::array();
  for (const auto& t : rec.test) {
    nlohmann::ordered_json entry;
    entry["sequence"] = t.sequence;
    if (t.reduction) {
      entry["error_reduction_percent"] = t.reduction->reduction_percent;
      entry["ci_percent"] = {t.reduction->lower_percent, t.reduction->upper_percent};
      entry["p_value"] = t.reduction->p_value;
    } else {
      entry["error_reduction_percent"] = nullptr;
      entry["ci_percent"] = nullptr;
      entry["p_value"] = nullptr;
    }
    entry["p_holm"] = t.p_holm;
    entry["pairs"] = t.pairs;
    entry["failures"] = t.failures;
    entry["verdict"] = to_string(t.verdict);
    test.push_back(std::move(entry));
  }
  out["test"] = std::move(test);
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
  for (const auto& t : rec.test) {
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
