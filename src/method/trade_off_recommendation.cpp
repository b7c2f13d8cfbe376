#include "method/trade_off_recommendation.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "core/paired_tests.hpp"

namespace slamtune::method {

double trade_off_score(const TradeOffCandidate& c, Prefer prefer) {
  if (!c.speedup) return -std::numeric_limits<double>::infinity();
  const double speed = std::log(c.speedup->speedup);
  return prefer == Prefer::accuracy ? c.mean_log_ratio
         : prefer == Prefer::speed  ? speed
                                    : c.mean_log_ratio + speed;
}

std::optional<std::size_t> pick_trade_off(const TradeOffOutcome& race, Prefer prefer) {
  std::optional<std::size_t> best;
  double best_score = 0.0;
  for (std::size_t i = 0; i < race.candidates.size(); ++i) {
    const auto& c = race.candidates[i];
    if (c.state != RaceState::survived || !c.speedup) continue;
    const double score = trade_off_score(c, prefer);
    if (!best || score > best_score) {
      best = i;
      best_score = score;
    }
  }
  return best;
}

AccuracyVerdict held_out_accuracy(const std::vector<double>& log_ratios, double margin,
                                  double alpha) {
  // A two-sided 1 - 2 alpha interval: each of its bounds is a one-sided bound at alpha.
  const auto r = paired_reduction(log_ratios, 1.0 - 2.0 * alpha);
  if (!r) return AccuracyVerdict::inconclusive;
  // In reductions (100 (1 - exp(-d))): the margin's bound d = -log(1 + margin) is -100 margin.
  const double margin_percent = -100.0 * margin;
  if (r->lower_percent > 0.0) return AccuracyVerdict::better;
  if (r->lower_percent > margin_percent) return AccuracyVerdict::not_worse;
  if (r->upper_percent < margin_percent) return AccuracyVerdict::worse;
  return AccuracyVerdict::inconclusive;
}

TradeOffTestSequence trade_off_test_sequence(const std::string& sequence,
                                             const FinishedRuns& default_runs,
                                             const FinishedRuns& config_runs, double margin,
                                             double alpha) {
  TradeOffTestSequence t;
  t.sequence = sequence;
  const bool default_copies = deterministic_on(default_runs, sequence);
  const bool config_copies = deterministic_on(config_runs, sequence);
  t.deterministic = default_copies && config_copies;
  std::vector<std::optional<double>> def_ate, cfg_ate;
  std::vector<double> cost_ratios;
  bool costs_known = true;
  const auto pair = [&](const FinishedRun& def, const FinishedRun& cfg) {
    def_ate.push_back(def.ate);
    cfg_ate.push_back(cfg.ate);
    if (!cfg.ate) ++t.failures;
    if (cfg.cost && def.cost && *cfg.cost > 0.0 && *def.cost > 0.0) {
      cost_ratios.push_back(std::log(*def.cost / *cfg.cost));
    } else {
      costs_known = false;
    }
  };
  // The repeats of one side on the sequence, in order.
  const auto runs_on = [&](const FinishedRuns& runs) {
    std::vector<std::pair<std::int64_t, const FinishedRun*>> out;
    for (const auto& [key, run] : runs) {
      if (key.first == sequence) out.emplace_back(key.second, &run);
    }
    return out;
  };
  const auto def_runs = runs_on(default_runs);
  const auto cfg_runs = runs_on(config_runs);
  if (t.deterministic) {
    pair(*def_runs.front().second, *cfg_runs.front().second);  // one pair is the evidence
  } else if (config_copies) {
    // A deterministic side's one value meets every run of the other.
    for (const auto& [r, run] : def_runs) pair(*run, *cfg_runs.front().second);
  } else {
    for (const auto& [r, run] : cfg_runs) {
      const auto partner = default_runs.find({sequence, default_copies ? 0 : r});
      if (partner != default_runs.end()) pair(partner->second, *run);
    }
  }
  t.pairs = cfg_ate.size();
  const auto log_ratios = paired_log_ratios(def_ate, cfg_ate);
  double sum = 0.0;
  std::size_t finite = 0;
  for (const double d : log_ratios) {
    if (std::isfinite(d)) {
      sum += d;
      ++finite;
    }
  }
  const double mean_log_ratio = finite > 0 ? sum / static_cast<double>(finite) : 0.0;
  t.error_ratio = std::exp(-mean_log_ratio);
  if (t.failures > 0 || t.pairs == 0) {
    t.verdict = t.failures > 0 ? AccuracyVerdict::worse : AccuracyVerdict::inconclusive;
  } else if (t.deterministic) {
    // No noise: the exact ratio decides.
    t.verdict = mean_log_ratio > 0.0                   ? AccuracyVerdict::better
                : mean_log_ratio > -std::log1p(margin) ? AccuracyVerdict::not_worse
                                                       : AccuracyVerdict::worse;
  } else {
    t.verdict = held_out_accuracy(log_ratios, margin, alpha);
  }
  if (costs_known && !cost_ratios.empty()) {
    if (cost_ratios.size() == 1) {
      Speedup s;
      s.speedup = s.lower = s.upper = std::exp(cost_ratios.front());
      t.speedup = s;
    } else {
      t.speedup = speedup_over_sequences(cost_ratios);
    }
  }
  return t;
}

TradeOffTest trade_off_test(const std::vector<std::string>& sequences,
                            const FinishedRuns& default_runs, const FinishedRuns& config_runs,
                            double margin, double alpha) {
  TradeOffTest test;
  std::vector<double> per_sequence;
  bool speed_known = true;
  for (const auto& sequence : sequences) {
    auto t = trade_off_test_sequence(sequence, default_runs, config_runs, margin, alpha);
    if (t.speedup) {
      per_sequence.push_back(std::log(t.speedup->speedup));
    } else {
      speed_known = false;
    }
    test.sequences.push_back(std::move(t));
  }
  if (speed_known && per_sequence.size() >= 2) {
    test.speedup = speedup_over_sequences(per_sequence);
  } else if (speed_known && per_sequence.size() == 1) {
    test.speedup = test.sequences.front().speedup;
  }
  test.recommendable = !test.sequences.empty();
  for (const auto& t : test.sequences) {
    if (t.failures > 0) {
      test.recommendable = false;
      test.reason = fmt::format("a test run failed on {}", t.sequence);
      break;
    }
    if (t.verdict == AccuracyVerdict::worse || t.verdict == AccuracyVerdict::inconclusive) {
      test.recommendable = false;
      test.reason = fmt::format("its accuracy on {} is {} (margin {:g} %)", t.sequence,
                                to_string(t.verdict), 100.0 * margin);
      break;
    }
  }
  if (test.recommendable && test.speedup && test.speedup->upper < 1.0) {
    // "As accurate, but faster" that is shown slower where it was never tuned is neither.
    test.recommendable = false;
    test.reason = fmt::format(
        "it is slower on the test sequences (speed-up {:.2f}x, 95 % CI "
        "{:.2f}-{:.2f})",
        test.speedup->speedup, test.speedup->lower, test.speedup->upper);
  }
  if (test.sequences.empty()) test.reason = "no test sequence measured it";
  return test;
}

namespace {

nlohmann::ordered_json interval(const std::optional<Speedup>& s) {
  if (!s) return nullptr;
  return nlohmann::ordered_json::array({s->lower, s->upper});
}

nlohmann::ordered_json value(const std::optional<Speedup>& s) {
  if (!s) return nullptr;
  return s->speedup;
}

}  // namespace

nlohmann::ordered_json trade_off_json(const TradeOffTest& test, Prefer prefer) {
  nlohmann::ordered_json j;
  j["prefer"] = to_string(prefer);
  j["speedup"] = value(test.speedup);
  j["speedup_ci"] = interval(test.speedup);
  j["recommendable"] = test.recommendable;
  if (!test.recommendable) j["reason"] = test.reason;
  j["test"] = nlohmann::ordered_json::array();
  for (const auto& t : test.sequences) {
    j["test"].push_back({{"sequence", t.sequence},
                         {"verdict", to_string(t.verdict)},
                         {"error_ratio", t.error_ratio},
                         {"speedup", value(t.speedup)},
                         {"speedup_ci", interval(t.speedup)},
                         {"pairs", t.pairs},
                         {"deterministic", t.deterministic}});
  }
  return j;
}

}  // namespace slamtune::method
