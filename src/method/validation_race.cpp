#include "method/validation_race.hpp"

#include <algorithm>
#include <cmath>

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

// The runs of repeats [0, n) on every sequence, in a fixed order; nullopt when one is missing
// (not finished yet).
std::optional<std::vector<std::optional<double>>> runs_up_to(
    const RaceRuns& runs, const std::vector<std::string>& sequences, std::size_t n) {
  std::vector<std::optional<double>> out;
  for (const auto& sequence : sequences) {
    for (std::size_t r = 0; r < n; ++r) {
      const auto it = runs.find({sequence, static_cast<std::int64_t>(r)});
      if (it == runs.end()) return std::nullopt;
      out.push_back(it->second);
    }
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

}  // namespace

RaceOutcome decide_race(const ValidateStep& step, const RaceRuns& default_runs,
                        const std::vector<RaceRuns>& candidates,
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
    const auto def = runs_up_to(default_runs, step.sequences, n);
    if (!def) {
      outcome.next_repeats = n;
      return outcome;
    }
    std::vector<std::vector<std::optional<double>>> cand(candidates.size());
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (!outcome.candidates[i].in_race()) continue;
      auto runs = runs_up_to(candidates[i], step.sequences, n);
      if (!runs) {
        outcome.next_repeats = n;
        return outcome;
      }
      cand[i] = std::move(*runs);
    }
    // Tests against the default.
    std::vector<double> log_ratio_means(candidates.size(), 0.0);
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      auto& c = outcome.candidates[i];
      if (!c.in_race()) continue;
      const auto d = paired_log_ratios(*def, cand[i]);
      c.pairs = d.size();
      c.failures = static_cast<std::size_t>(
          std::count_if(cand[i].begin(), cand[i].end(), [](const auto& v) { return !v; }));
      c.test = wilcoxon_signed_rank(d);
      c.mean_log_ratio = mean_of_finite(d);
      c.reduction_percent = 100.0 * (1.0 - std::exp(-c.mean_log_ratio));
      log_ratio_means[i] = c.mean_log_ratio;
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
      if (outcome.candidates[i].in_race() && (!best || log_ratio_means[i] > log_ratio_means[*best]))
        best = i;
    }
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      auto& c = outcome.candidates[i];
      if (c.state != RaceState::undecided || !best || i == *best) continue;
      std::vector<double> behind;  // log(ATE_candidate / ATE_best) > 0: behind the best
      for (std::size_t k = 0; k < cand[i].size(); ++k)
        behind.push_back(std::log(std::max(*cand[i][k], 1e-12) / std::max(*cand[*best][k], 1e-12)));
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
  }
  outcome.finished = true;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const auto& c = outcome.candidates[i];
    if (c.state == RaceState::survived &&
        (!outcome.winner || c.mean_log_ratio > outcome.candidates[*outcome.winner].mean_log_ratio))
      outcome.winner = i;
  }
  return outcome;
}

}  // namespace slamtune::method
