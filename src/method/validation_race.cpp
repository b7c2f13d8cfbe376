#include "method/validation_race.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace slamtune::method {

std::string to_string(RaceState state) {
  switch (state) {
    case RaceState::undecided:
      return "undecided";
    case RaceState::survived:
      return "survived";
    case RaceState::worse_than_default:
      return "worse than the default";
    case RaceState::worse_than_best:
      return "worse than the best candidate";
    case RaceState::failed:
      return "a run failed";
    case RaceState::not_eligible:
      return "did not pass eq. 4.1";
  }
  return "?";
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// One config at one look: per validation sequence the mean log ATE over the runs the look uses
// (+inf when one of them failed), or nothing when a run the look needs has not finished.
struct LookValues {
  std::vector<double> mean_log_ate;
  std::vector<double> mean_log_cost;  // NaN where a run the look uses has no cost
  std::vector<std::size_t> repeats_needed;
  std::size_t runs = 0;
  std::size_t failures = 0;
  std::size_t deterministic_sequences = 0;
  bool ready = true;
};

LookValues look_values(const FinishedRuns& runs, const std::vector<std::string>& sequences,
                       std::size_t n) {
  LookValues out;
  for (const auto& sequence : sequences) {
    const std::size_t needed = repeats_needed(runs, sequence, n);
    out.repeats_needed.push_back(needed);
    // While the first two repeats are unknown, `needed` is 2 for a look of more seeds, and the
    // look is not ready (a run of [0, n) is missing) until they are in and say how many more
    // it needs.
    const bool copies = n >= 2 && deterministic_on(runs, sequence);
    const std::size_t used = copies ? 1 : n;
    double sum = 0.0;
    double cost_sum = 0.0;
    for (std::size_t r = 0; r < used; ++r) {
      const auto it = runs.find({sequence, static_cast<std::int64_t>(r)});
      if (it == runs.end()) {
        out.ready = false;
        break;
      }
      ++out.runs;
      const auto& cost = it->second.cost;
      cost_sum += cost && *cost > 0.0 ? std::log(*cost) : std::numeric_limits<double>::quiet_NaN();
      if (!it->second.ate) {
        ++out.failures;
        sum = kInfinity;
      } else if (std::isfinite(sum)) {
        sum += std::log(std::max(*it->second.ate, 1e-12));
      }
    }
    out.deterministic_sequences += copies;
    out.mean_log_ate.push_back(sum / static_cast<double>(used));
    out.mean_log_cost.push_back(cost_sum / static_cast<double>(used));
  }
  return out;
}

double mean_of_finite(const std::vector<double>& values) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  }
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}

// a - b per sequence, where +inf - +inf (both failed) is no difference.
std::vector<double> differences(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out;
  for (std::size_t s = 0; s < a.size(); ++s)
    out.push_back(std::isinf(a[s]) && std::isinf(b[s]) ? 0.0 : a[s] - b[s]);
  return out;
}

}  // namespace

RaceOutcome decide_race(const studyfile::ValidateStep& step, const FinishedRuns& default_runs,
                        const std::vector<FinishedRuns>& candidates,
                        const std::vector<bool>& eligible) {
  RaceOutcome outcome;
  const auto looks = step.looks();
  outcome.looks_planned = looks.size();
  outcome.threshold = step.alpha / static_cast<double>(looks.size());
  outcome.candidates.resize(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (i < eligible.size() && !eligible[i]) outcome.candidates[i].state = RaceState::not_eligible;
  }
  const auto any_undecided = [&] {
    return std::any_of(outcome.candidates.begin(), outcome.candidates.end(),
                       [](const auto& c) { return c.state == RaceState::undecided; });
  };
  for (std::size_t look = 0; look < looks.size(); ++look) {
    if (!any_undecided()) break;
    const std::size_t n = looks[look];
    const auto def = look_values(default_runs, step.sequences, n);
    std::vector<LookValues> cand(candidates.size());
    bool ready = def.ready;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (!outcome.candidates[i].in_race()) continue;
      cand[i] = look_values(candidates[i], step.sequences, n);
      ready = ready && cand[i].ready;
    }
    if (!ready) {
      outcome.next_repeats = n;
      outcome.repeats_needed.assign(candidates.size() + 1, {});
      outcome.repeats_needed[0] = def.repeats_needed;
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (outcome.candidates[i].in_race()) outcome.repeats_needed[i + 1] = cand[i].repeats_needed;
      }
      return outcome;
    }
    outcome.default_deterministic_sequences = def.deterministic_sequences;
    // Tests against the default, across the sequences.
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      auto& c = outcome.candidates[i];
      if (!c.in_race()) continue;
      c.sequence_log_ratios = differences(def.mean_log_ate, cand[i].mean_log_ate);
      c.runs = cand[i].runs;
      c.failures = cand[i].failures;
      c.deterministic_sequences = cand[i].deterministic_sequences;
      c.test = wilcoxon_signed_rank(c.sequence_log_ratios);
      c.mean_log_ratio = mean_of_finite(c.sequence_log_ratios);
      c.reduction_percent = 100.0 * (1.0 - std::exp(-c.mean_log_ratio));
      if (c.failures > 0) {  // also for a survivor: a config that crashes is never recommended
        c.state = RaceState::failed;
      } else if (c.state == RaceState::undecided && c.test.p_less < step.alpha) {
        c.state = RaceState::worse_than_default;
      }
      if (!c.in_race()) c.decided_at_look = look + 1;
    }
    // Against the best candidate still in the race (none of them failed a run).
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const auto& c = outcome.candidates[i];
      if (c.in_race() && (!best || c.mean_log_ratio > outcome.candidates[*best].mean_log_ratio))
        best = i;
    }
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      auto& c = outcome.candidates[i];
      if (c.state != RaceState::undecided || !best || i == *best) continue;
      // log(ATE_candidate / ATE_best) per sequence > 0: behind the best.
      const auto behind = differences(cand[i].mean_log_ate, cand[*best].mean_log_ate);
      if (wilcoxon_signed_rank(behind).p_greater < step.alpha) {
        c.state = RaceState::worse_than_best;
        c.decided_at_look = look + 1;
      }
    }
    // Survival: Holm over every candidate that entered; those out of the race count as p = 1,
    // which can only make the others' adjusted p larger (conservative).
    std::vector<double> p(candidates.size(), 1.0);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (outcome.candidates[i].in_race()) p[i] = outcome.candidates[i].test.p_greater;
    }
    const auto adjusted = holm_adjust(p);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      auto& c = outcome.candidates[i];
      if (!c.in_race()) continue;
      c.p_holm = adjusted[i];
      if (c.state == RaceState::undecided && adjusted[i] < outcome.threshold) {
        c.state = RaceState::survived;
        c.decided_at_look = look + 1;
      }
    }
    outcome.looks_done = look + 1;
    // A next look that would run nothing new cannot change a decision: drop it and the rest.
    if (any_undecided() && look + 1 < looks.size()) {
      bool adds_runs = def.deterministic_sequences < step.sequences.size();
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (outcome.candidates[i].in_race())
          adds_runs = adds_runs || cand[i].deterministic_sequences < step.sequences.size();
      }
      if (!adds_runs) {
        outcome.looks_dropped = looks.size() - outcome.looks_done;
        break;
      }
    }
  }
  outcome.finished = true;
  bool all_copies = outcome.default_deterministic_sequences == step.sequences.size();
  bool any_ran = false;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const auto& c = outcome.candidates[i];
    if (c.state == RaceState::not_eligible) continue;
    any_ran = true;
    all_copies = all_copies && c.deterministic_sequences == step.sequences.size();
    if (c.state == RaceState::survived &&
        (!outcome.winner || c.mean_log_ratio > outcome.candidates[*outcome.winner].mean_log_ratio))
      outcome.winner = i;
  }
  outcome.deterministic = all_copies && any_ran && outcome.looks_done > 0;
  return outcome;
}

std::string to_string(AccuracyVerdict verdict) {
  switch (verdict) {
    case AccuracyVerdict::better:
      return "better";
    case AccuracyVerdict::not_worse:
      return "not_worse";
    case AccuracyVerdict::inconclusive:
      return "inconclusive";
    case AccuracyVerdict::worse:
      return "worse";
  }
  return "?";
}

std::string to_string(SpeedState state) {
  switch (state) {
    case SpeedState::undecided:
      return "undecided";
    case SpeedState::faster:
      return "faster";
    case SpeedState::slower:
      return "slower";
    case SpeedState::unknown:
      return "unknown";
  }
  return "?";
}

namespace {

std::vector<double> shifted(const std::vector<double>& values, double by) {
  std::vector<double> out;
  for (const double v : values) out.push_back(v + by);  // +-inf stay infinite
  return out;
}

void check_margin(double margin) {
  if (!(margin > 0.0 && margin < 1.0)) {
    throw std::invalid_argument("a non-inferiority margin must be in (0, 100 %)");
  }
}

}  // namespace

MarginTest accuracy_within_margin(const std::vector<double>& log_ratios, double margin,
                                  double alpha) {
  check_margin(margin);
  MarginTest t;
  t.superiority = wilcoxon_signed_rank(log_ratios);
  t.within_margin = wilcoxon_signed_rank(shifted(log_ratios, std::log1p(margin)));
  if (t.superiority.p_greater < alpha) {
    t.verdict = AccuracyVerdict::better;
  } else if (t.within_margin.p_greater < alpha) {
    t.verdict = AccuracyVerdict::not_worse;
  } else if (t.within_margin.p_less < alpha) {
    t.verdict = AccuracyVerdict::worse;
  }
  return t;
}

std::optional<Speedup> speedup_over_sequences(const std::vector<double>& log_cost_ratios,
                                              double level) {
  std::vector<double> finite;
  for (const double e : log_cost_ratios) {
    if (std::isfinite(e)) finite.push_back(e);
  }
  if (finite.size() < 2 || finite.size() != log_cost_ratios.size()) return std::nullopt;
  // paired_reduction works on log ratios d with reduction 100 (1 - exp(-d)); the speed-up is
  // exp(d) = 1 / (1 - reduction / 100).
  const auto reduction = paired_reduction(finite, level);
  if (!reduction) return std::nullopt;
  const auto back = [](double percent) { return 1.0 / (1.0 - percent / 100.0); };
  Speedup s;
  s.speedup = back(reduction->reduction_percent);
  s.lower = back(reduction->lower_percent);
  s.upper = back(reduction->upper_percent);
  s.test = wilcoxon_signed_rank(finite);
  return s;
}

TradeOffOutcome decide_trade_off_race(const studyfile::ValidateStep& step, double margin,
                                      const FinishedRuns& default_runs,
                                      const std::vector<FinishedRuns>& candidates,
                                      const std::vector<bool>& eligible) {
  check_margin(margin);
  TradeOffOutcome outcome;
  outcome.margin = margin;
  const auto looks = step.looks();
  outcome.looks_planned = looks.size();
  outcome.threshold = step.alpha / static_cast<double>(looks.size());
  outcome.candidates.resize(candidates.size());
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (i < eligible.size() && !eligible[i]) outcome.candidates[i].state = RaceState::not_eligible;
  }
  // A candidate still needs runs while one of its claims is open.
  const auto open = [](const TradeOffCandidate& c) {
    if (!c.in_race()) return false;
    const bool accuracy_done =
        c.accuracy == AccuracyVerdict::better || c.accuracy == AccuracyVerdict::not_worse;
    const bool speed_done = c.speed == SpeedState::faster || c.speed == SpeedState::slower ||
                            c.speed == SpeedState::unknown;
    return !(accuracy_done && speed_done);
  };
  const auto any_open = [&] {
    return std::any_of(outcome.candidates.begin(), outcome.candidates.end(), open);
  };
  for (std::size_t look = 0; look < looks.size(); ++look) {
    if (!any_open()) break;
    const std::size_t n = looks[look];
    const auto def = look_values(default_runs, step.sequences, n);
    std::vector<LookValues> cand(candidates.size());
    bool ready = def.ready;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (!open(outcome.candidates[i])) continue;
      cand[i] = look_values(candidates[i], step.sequences, n);
      ready = ready && cand[i].ready;
    }
    if (!ready) {
      outcome.next_repeats = n;
      outcome.repeats_needed.assign(candidates.size() + 1, {});
      outcome.repeats_needed[0] = def.repeats_needed;
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (open(outcome.candidates[i])) outcome.repeats_needed[i + 1] = cand[i].repeats_needed;
      }
      return outcome;
    }
    std::vector<double> p_better(candidates.size(), 1.0);
    std::vector<double> p_not_worse(candidates.size(), 1.0);
    std::vector<double> p_faster(candidates.size(), 1.0);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      auto& c = outcome.candidates[i];
      if (!open(c)) continue;
      c.sequence_log_ratios = differences(def.mean_log_ate, cand[i].mean_log_ate);
      c.sequence_log_cost_ratios = differences(def.mean_log_cost, cand[i].mean_log_cost);
      c.runs = cand[i].runs;
      c.failures = cand[i].failures;
      c.mean_log_ratio = mean_of_finite(c.sequence_log_ratios);
      c.margin_test = accuracy_within_margin(c.sequence_log_ratios, margin, step.alpha);
      c.speedup = speedup_over_sequences(c.sequence_log_cost_ratios);
      // A claim shown at an earlier look stays shown (that look's test was at the threshold).
      const bool shown =
          c.accuracy == AccuracyVerdict::better || c.accuracy == AccuracyVerdict::not_worse;
      if (c.failures > 0) {
        c.state = RaceState::failed;
      } else if (!shown && c.margin_test.within_margin.p_less < step.alpha) {
        c.state = RaceState::worse_than_default;  // worse beyond the margin: out
        c.accuracy = AccuracyVerdict::worse;
      }
      if (!c.in_race()) {
        c.decided_at_look = look + 1;
        continue;
      }
      p_better[i] = c.margin_test.superiority.p_greater;
      p_not_worse[i] = c.margin_test.within_margin.p_greater;
      if (c.speedup) {
        p_faster[i] = c.speedup->test.p_greater;
        if (c.speed == SpeedState::undecided && c.speedup->test.p_less < step.alpha)
          c.speed = SpeedState::slower;
      } else {
        c.speed = SpeedState::unknown;
      }
    }
    // Holm over every candidate that entered; those out count as p = 1 (conservative).
    const auto holm_better = holm_adjust(p_better);
    const auto holm_not_worse = holm_adjust(p_not_worse);
    const auto holm_faster = holm_adjust(p_faster);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      auto& c = outcome.candidates[i];
      if (!open(c)) continue;
      c.p_holm_better = holm_better[i];
      c.p_holm_not_worse = holm_not_worse[i];
      c.p_holm_faster = holm_faster[i];
      if (holm_better[i] < outcome.threshold) {
        c.accuracy = AccuracyVerdict::better;
      } else if (holm_not_worse[i] < outcome.threshold) {
        if (c.accuracy != AccuracyVerdict::better) c.accuracy = AccuracyVerdict::not_worse;
      }
      if (c.speed == SpeedState::undecided && holm_faster[i] < outcome.threshold)
        c.speed = SpeedState::faster;
      const bool accurate =
          c.accuracy == AccuracyVerdict::better || c.accuracy == AccuracyVerdict::not_worse;
      if (accurate && c.speed == SpeedState::faster) {
        c.state = RaceState::survived;
        c.decided_at_look = look + 1;
      }
    }
    outcome.looks_done = look + 1;
  }
  outcome.finished = true;
  return outcome;
}

}  // namespace slamtune::method
