#include "optim/hyperband.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slamtune::optim {
namespace {

// Tolerance for the paper's floors and ceilings on products of powers of eta, so that
// 81 * 3^-4 counts as exactly 1 and not 0.9999999999999999.
constexpr double kSlack = 1e-9;

double snap(double x) {
  const double r = std::round(x);
  return std::abs(x - r) <= kSlack * std::max(1.0, std::abs(x)) ? r : x;
}

std::size_t floor_count(double x) {
  return static_cast<std::size_t>(std::floor(x + kSlack));
}

}  // namespace

std::string_view to_string(ResourceKind kind) {
  switch (kind) {
    case ResourceKind::kRepeats:
      return "repeats";
    case ResourceKind::kFrames:
      return "frames";
    case ResourceKind::kBoth:
      return "both";
  }
  return "?";
}

std::optional<ResourceKind> resource_kind_from_string(std::string_view text) {
  if (text == "repeats") return ResourceKind::kRepeats;
  if (text == "frames") return ResourceKind::kFrames;
  if (text == "both") return ResourceKind::kBoth;
  return std::nullopt;
}

std::vector<BracketPlan> hyperband_brackets(double max_resource, double eta) {
  if (!(max_resource >= 1.0) || !std::isfinite(max_resource)) {
    throw std::invalid_argument("Hyperband max_resource R must be >= 1");
  }
  if (!(eta > 1.0) || !std::isfinite(eta)) throw std::invalid_argument("Hyperband eta must be > 1");
  // s_max = floor(log_eta R), counted so that R = eta^k gives exactly k.
  int s_max = 0;
  while (std::pow(eta, s_max + 1) <= max_resource * (1 + kSlack)) ++s_max;
  std::vector<BracketPlan> brackets;
  for (int s = s_max; s >= 0; --s) {
    BracketPlan b;
    b.s = s;
    const double n_real = (s_max + 1) * std::pow(eta, s) / (s + 1);
    const auto n = static_cast<std::size_t>(std::ceil(n_real - kSlack));
    std::size_t size = n;
    for (int i = 0; i <= s; ++i) {
      const std::size_t n_i = floor_count(static_cast<double>(n) * std::pow(eta, -i));
      Rung rung;
      rung.configs = size;
      rung.resource = snap(max_resource * std::pow(eta, i - s));
      rung.keep = floor_count(static_cast<double>(n_i) / eta);
      b.rungs.push_back(rung);
      size = std::min(rung.keep, size);
    }
    brackets.push_back(std::move(b));
  }
  return brackets;
}

std::size_t hyperband_evaluations(const std::vector<BracketPlan>& brackets) {
  std::size_t total = 0;
  for (const auto& b : brackets) {
    for (const auto& r : b.rungs) total += r.configs;
  }
  return total;
}

double hyperband_cost(const std::vector<BracketPlan>& brackets, double max_resource) {
  double total = 0.0;
  for (const auto& b : brackets) {
    for (const auto& r : b.rungs) total += static_cast<double>(r.configs) * r.resource;
  }
  return total / max_resource;
}

Fidelity fidelity_for(double resource, const HyperbandOptions& options) {
  Fidelity f;
  f.resource = resource;
  const double fraction = std::min(1.0, resource / options.max_resource);
  switch (options.resource) {
    case ResourceKind::kRepeats:
      f.repeats = std::max(1, static_cast<int>(std::lround(resource)));
      break;
    case ResourceKind::kFrames:
      f.frames_fraction = fraction;
      break;
    case ResourceKind::kBoth: {
      // The first R / max_repeats units buy frames, the rest repeats of the whole sequence.
      const double full = options.max_resource / options.max_repeats;
      f.frames_fraction = std::min(1.0, resource / full);
      f.repeats = std::max(1, static_cast<int>(std::lround(resource / full)));
      break;
    }
  }
  return f;
}

Hyperband::Hyperband(SearchSpace space, HyperbandOptions options, std::uint64_t seed)
    : Optimizer(std::move(space)), options_(options), rng_(seed) {
  plan_ = hyperband_brackets(options_.max_resource, options_.eta);
  if (options_.max_repeats < 1) throw std::invalid_argument("Hyperband max_repeats must be >= 1");
}

bool Hyperband::search_finished() const {
  return options_.iterations != 0 && started_ >= options_.iterations * plan_.size() &&
         active_.empty();
}

Config Hyperband::new_config(double /*resource*/) {
  return space().sample(rng_);
}

bool Hyperband::start_next_bracket() {
  if (options_.iterations != 0 && started_ >= options_.iterations * plan_.size()) return false;
  Bracket b;
  b.index = started_;
  b.plan = &plan_[started_ % plan_.size()];
  b.rung_size = b.plan->rungs.front().configs;
  ++started_;
  active_.push_back(std::move(b));
  return true;
}

std::vector<Optimizer::Proposal> Hyperband::propose(std::size_t n, TrialId first_id) {
  std::vector<Proposal> proposals;
  while (proposals.size() < n) {
    Bracket* open = nullptr;
    for (auto& b : active_) {
      if (b.trials.size() < b.rung_size) {
        open = &b;
        break;
      }
    }
    if (!open) {
      if (!start_next_bracket()) break;
      continue;
    }
    const Rung& rung = open->plan->rungs[open->rung];
    if (open->rung == 0 && open->configs.size() == open->trials.size()) {
      open->configs.push_back(new_config(rung.resource));
    }
    const TrialId id = first_id + proposals.size();
    open->trials.push_back(id);
    bracket_of_[id] = open->index;
    proposals.push_back({open->configs[open->trials.size() - 1],
                         fidelity_for(rung.resource, options_), static_cast<int>(open->index),
                         static_cast<int>(open->rung)});
  }
  return proposals;
}

void Hyperband::observe(const TrialRecord& record) {
  const auto it = bracket_of_.find(record.request.id);
  if (it == bracket_of_.end()) throw std::logic_error("Hyperband told about an unknown trial");
  const std::size_t index = it->second;
  bracket_of_.erase(it);
  auto b = std::find_if(active_.begin(), active_.end(),
                        [&](const Bracket& x) { return x.index == index; });
  if (b == active_.end()) throw std::logic_error("Hyperband trial of a finished bracket");
  ++b->told;
  on_result(record);
  if (b->told == b->rung_size) advance(*b);
}

void Hyperband::advance(Bracket& bracket) {
  const Rung& rung = bracket.plan->rungs[bracket.rung];
  std::vector<const TrialRecord*> ranked;
  for (const TrialId id : bracket.trials) ranked.push_back(&trials()[id]);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const TrialRecord* a, const TrialRecord* b) { return ranks_before(*a, *b); });
  std::vector<Config> promoted;
  for (const auto* r : ranked) {
    if (promoted.size() >= rung.keep || !r->outcome->ok()) break;
    promoted.push_back(r->request.config);
  }
  const bool last = bracket.rung + 1 >= bracket.plan->rungs.size();
  if (last || promoted.empty()) {
    const std::size_t index = bracket.index;
    std::erase_if(active_, [&](const Bracket& x) { return x.index == index; });
    return;
  }
  ++bracket.rung;
  bracket.configs = std::move(promoted);
  bracket.trials.clear();
  bracket.told = 0;
  bracket.rung_size = bracket.configs.size();
}

}  // namespace slamtune::optim
