#include "analysis/ablation_path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace slamtune::analysis {

namespace {

// The runs of `config` on every sequence x repeat in a fixed order; nullopt when one is
// missing.
std::optional<std::vector<std::optional<double>>> runs_of(
    const Config& config, const std::vector<std::string>& sequences, std::size_t repeats,
    const std::map<std::string, RaceRuns>& runs) {
  const auto it = runs.find(config_key(config));
  if (it == runs.end()) return std::nullopt;
  std::vector<std::optional<double>> out;
  for (const auto& sequence : sequences) {
    for (std::size_t r = 0; r < repeats; ++r) {
      const auto run = it->second.find({sequence, static_cast<std::int64_t>(r)});
      if (run == it->second.end()) return std::nullopt;
      out.push_back(run->second);
    }
  }
  return out;
}

double mean_ate(const std::vector<std::optional<double>>& runs) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& r : runs) {
    if (!r) return std::numeric_limits<double>::infinity();  // a failure: no mean to speak of
    sum += *r;
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

double mean_or_minus_infinity(const std::vector<double>& d) {
  double sum = 0.0;
  for (const double x : d) {
    if (std::isinf(x) && x < 0) return -std::numeric_limits<double>::infinity();
    if (std::isfinite(x)) sum += x;
  }
  return d.empty() ? 0.0 : sum / static_cast<double>(d.size());
}

}  // namespace

AblationPath decide_ablation(const Config& source, const Config& target,
                             const std::vector<std::string>& sequences, std::size_t repeats,
                             double alpha, const std::map<std::string, RaceRuns>& runs,
                             bool racing) {
  AblationPath path;
  path.source = source;
  path.target = target;
  path.configs_run = runs.size();
  std::vector<std::string> remaining;
  for (const auto& [name, value] : target) {
    const auto it = source.find(name);
    if (it == source.end() || it->second != value) remaining.push_back(name);
  }
  Config current = source;
  if (!runs_of(current, sequences, repeats, runs)) {
    path.to_run = {{current, repeats}};
    return path;
  }
  path.source_mean_ate = mean_ate(*runs_of(current, sequences, repeats, runs));
  constexpr std::size_t kFirstLook = 2;  // seeds per sequence before racing may drop anyone
  while (!remaining.empty()) {
    std::vector<Config> candidates;
    for (const auto& name : remaining) {
      Config next = current;
      next[name] = target.at(name);
      candidates.push_back(std::move(next));
    }
    std::vector<bool> alive(candidates.size(), true);
    std::size_t n = racing ? std::min(kFirstLook, repeats) : repeats;
    std::vector<std::vector<std::optional<double>>> at_n(candidates.size());
    while (true) {
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (!alive[i]) continue;
        if (auto r = runs_of(candidates[i], sequences, n, runs)) {
          at_n[i] = std::move(*r);
        } else {
          path.to_run.push_back({candidates[i], n});
        }
      }
      if (!path.to_run.empty()) return path;
      if (n >= repeats) break;
      // Racing: the best so far, and whoever is significantly behind it, stops.
      const auto current_at_n = *runs_of(current, sequences, n, runs);
      std::optional<std::size_t> best;
      double best_score = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (!alive[i]) continue;
        const double score = mean_or_minus_infinity(paired_log_ratios(current_at_n, at_n[i]));
        if (!best || score > best_score) {
          best = i;
          best_score = score;
        }
      }
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        if (!alive[i] || i == *best) continue;
        // log(ATE_best / ATE_candidate) < 0: the candidate's error is above the best's.
        if (wilcoxon_signed_rank(paired_log_ratios(at_n[*best], at_n[i])).p_less < alpha)
          alive[i] = false;
      }
      ++n;
    }
    const auto current_runs = *runs_of(current, sequences, repeats, runs);
    std::optional<std::size_t> best;
    std::vector<double> best_d;
    double best_score = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (!alive[i]) continue;
      const auto d = paired_log_ratios(current_runs, at_n[i]);
      const double score = mean_or_minus_infinity(d);
      if (!best || score > best_score) {
        best = i;
        best_score = score;
        best_d = d;
      }
    }
    AblationStage stage;
    stage.parameter = remaining[*best];
    stage.value = target.at(stage.parameter);
    stage.config = candidates[*best];
    stage.candidates = candidates.size();
    stage.raced_out = static_cast<std::size_t>(std::count(alive.begin(), alive.end(), false));
    stage.mean_ate = mean_ate(at_n[*best]);
    stage.gain = paired_reduction(best_d);
    stage.p_selected =
        stage.gain ? std::min(1.0, stage.gain->p_value * static_cast<double>(candidates.size()))
                   : 1.0;
    path.stages.push_back(stage);
    current = candidates[*best];
    remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(*best));
  }
  const auto final_runs = *runs_of(current, sequences, repeats, runs);
  std::vector<double> p;
  for (const auto& stage : path.stages) p.push_back(stage.p_selected);
  const auto adjusted = holm_adjust(p);
  for (std::size_t i = 0; i < path.stages.size(); ++i) {
    auto& stage = path.stages[i];
    stage.p_holm = adjusted[i];
    stage.passenger = !stage.gain || stage.p_holm >= alpha || stage.gain->reduction_percent <= 0.0;
  }
  // The target without its passengers, measured against the target itself.
  Config lean = source;
  for (const auto& stage : path.stages) {
    if (!stage.passenger) lean[stage.parameter] = stage.value;
  }
  path.without_passengers = lean;
  const auto lean_runs = runs_of(lean, sequences, repeats, runs);
  if (!lean_runs) {
    path.to_run = {{lean, repeats}};
    return path;
  }
  path.without_passengers_mean_ate = mean_ate(*lean_runs);
  path.without_passengers_vs_target = paired_reduction(paired_log_ratios(final_runs, *lean_runs));
  path.finished = true;
  return path;
}

}  // namespace slamtune::analysis
