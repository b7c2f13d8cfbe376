#include "optim/optimizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "optim/pareto.hpp"

namespace slamtune::optim {
namespace {

// FNV-1a over the requests' text: stable across runs and platforms.
std::uint64_t digest_of(const std::vector<TrialRequest>& requests) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto mix = [&h](const std::string& text) {
    for (const unsigned char c : text) {
      h ^= c;
      h *= 0x100000001b3ULL;
    }
    h ^= 0xff;
    h *= 0x100000001b3ULL;
  };
  for (const auto& r : requests) {
    mix(config_key(r.config));
    mix(to_string(ParamValue{r.fidelity.resource}) + "/" + std::to_string(r.fidelity.repeats) +
        "/" + to_string(ParamValue{r.fidelity.frames_fraction}));
    // Only when set, so that the logs of studies without confirmation keep their digests.
    if (r.confirms) mix("confirms");
  }
  return h;
}

}  // namespace

Outcome Outcome::success(double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("an outcome value must be finite; tell a failure instead");
  }
  Outcome o;
  o.values_ = {value};
  return o;
}

Outcome Outcome::of_objectives(std::vector<double> values, double violation) {
  if (values.empty()) throw std::invalid_argument("an outcome needs at least one objective value");
  for (const double v : values) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument("an outcome value must be finite; tell a failure instead");
    }
  }
  if (!(std::isfinite(violation) && violation >= 0.0)) {
    throw std::invalid_argument("a constraint violation must be finite and >= 0");
  }
  Outcome o;
  o.values_ = std::move(values);
  o.violation_ = violation;
  return o;
}

Outcome Outcome::failure(std::string cause) {
  Outcome o;
  o.cause_ = std::move(cause);
  return o;
}

double Outcome::value() const {
  if (values_.empty()) throw std::logic_error("a failed outcome has no value");
  if (values_.size() > 1) {
    throw std::logic_error("an outcome of " + std::to_string(values_.size()) +
                           " objectives has no single value");
  }
  return values_.front();
}

const std::vector<double>& Outcome::values() const {
  if (values_.empty()) throw std::logic_error("a failed outcome has no value");
  return values_;
}

nlohmann::json to_json(const Event& event) {
  if (event.kind == Event::Kind::kAsk) {
    return {{"ask", event.count}, {"returned", event.returned}, {"digest", event.digest}};
  }
  nlohmann::json j = {{"tell", event.id}};
  if (event.outcome && event.outcome->ok()) {
    // One feasible objective is written as before, so single-objective logs do not change.
    if (event.outcome->objectives() == 1 && event.outcome->feasible()) {
      j["value"] = event.outcome->values().front();
    } else {
      j["values"] = event.outcome->values();
      if (!event.outcome->feasible()) j["violation"] = event.outcome->violation();
    }
  } else {
    j["failure"] = event.outcome ? event.outcome->cause() : std::string();
  }
  return j;
}

nlohmann::json to_json(const std::vector<Event>& events) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& e : events) j.push_back(to_json(e));
  return j;
}

std::vector<Event> events_from_json(const nlohmann::json& json) {
  if (!json.is_array()) throw std::invalid_argument("an event log must be a JSON array");
  std::vector<Event> events;
  for (const auto& j : json) {
    Event e;
    if (j.contains("ask")) {
      e.kind = Event::Kind::kAsk;
      e.count = j.at("ask").get<std::size_t>();
      e.returned = j.value("returned", e.count);
      e.digest = j.value("digest", std::uint64_t{0});
    } else if (j.contains("tell")) {
      e.kind = Event::Kind::kTell;
      e.id = j.at("tell").get<TrialId>();
      if (j.contains("value")) {
        e.outcome = Outcome::success(j.at("value").get<double>());
      } else if (j.contains("values")) {
        e.outcome = Outcome::of_objectives(j.at("values").get<std::vector<double>>(),
                                           j.value("violation", 0.0));
      } else {
        e.outcome = Outcome::failure(j.value("failure", std::string()));
      }
    } else {
      throw std::invalid_argument("an event must have \"ask\" or \"tell\": " +
                                  j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
    }
    events.push_back(std::move(e));
  }
  return events;
}

Optimizer::Optimizer(SearchSpace space) : space_(std::move(space)) {
  if (space_.empty()) throw std::invalid_argument("an optimiser needs a non-empty search space");
}

std::vector<TrialRequest> Optimizer::ask(std::size_t n) {
  std::vector<TrialRequest> requests;
  const auto add = [&](Proposal p, bool confirms) {
    TrialRequest r{trials_.size(), std::move(p.config), p.fidelity, p.group, p.stage, confirms};
    trials_.push_back({r, std::nullopt});
    requests.push_back(std::move(r));
  };
  if (n > 0) {
    // Confirmations first: the incumbent should not wait behind a batch of new configs.
    while (requests.size() < n && !confirmations_.empty()) {
      add(std::move(confirmations_.front()), true);
      confirmations_.pop_front();
    }
    const std::size_t wanted = n - requests.size();
    if (wanted > 0 && !search_finished()) {
      auto proposals = propose(wanted, trials_.size());
      if (proposals.size() > wanted) throw std::logic_error("optimiser proposed more than asked");
      for (auto& p : proposals) add(std::move(p), false);
    }
    outstanding_ += requests.size();
  }
  events_.push_back({Event::Kind::kAsk, n, requests.size(), digest_of(requests), 0, std::nullopt});
  return requests;
}

void Optimizer::tell(TrialId id, const Outcome& outcome) {
  if (id >= trials_.size()) {
    throw std::invalid_argument("tell: trial " + std::to_string(id) + " was never asked");
  }
  auto& record = trials_[id];
  if (record.outcome) {
    throw std::invalid_argument("tell: trial " + std::to_string(id) + " was told before");
  }
  if (outcome.ok() && outcome.objectives() != objectives_) {
    throw std::invalid_argument("tell: trial " + std::to_string(id) + " has " +
                                std::to_string(outcome.objectives()) + " objective values, the " +
                                "optimiser " + std::to_string(objectives_));
  }
  if (outcome.ok() && !outcome.feasible() && !multi_objective()) {
    throw std::invalid_argument("tell: the " + std::string(kind()) +
                                " optimiser takes no constraints; use nsga2 or motpe");
  }
  record.outcome = outcome;
  --outstanding_;
  events_.push_back({Event::Kind::kTell, 0, 0, 0, id, outcome});
  // One key for the pooling and the race: a tell on a 10,000-trial history stays a few us.
  const std::string key = config_key(record.request.config);
  pool(record, key);
  if (record.request.confirms) {
    confirming_.erase(key);
  } else {
    observe(record);
  }
  queue_confirmation(record, key);
}

bool Optimizer::finished() const {
  if (!search_finished() || !confirmations_.empty()) return false;
  // A trial still out could make its config a challenger that needs confirming.
  return confirmation_runs_ <= 1 || outstanding_ == 0;
}

std::size_t Optimizer::proposals_independent_of_outcomes() const {
  if (confirmation_runs_ > 1 || !confirmations_.empty()) return 0;
  return search_proposals_independent_of_outcomes();
}

void Optimizer::pool(const TrialRecord& record, const std::string& key) {
  const double fraction = record.request.fidelity.frames_fraction;
  const auto [it, inserted] = estimates_[fraction].try_emplace(key);
  ConfigEstimate& e = it->second;
  if (inserted) {
    e.config = record.request.config;
    e.frames_fraction = fraction;
    e.first = record.request.id;
  }
  const bool ranked = fraction == full_frames_fraction();
  const auto ranking = [&] { return RankKey{e.mean(), e.first, key}; };
  if (ranked && !e.failed && e.runs > 0) {
    ranked_all_.erase(ranking());
    ranked_qualified_.erase(ranking());
  }
  if (record.outcome->ok()) {
    const int repeats = std::max(record.request.fidelity.repeats, 1);
    if (objectives_ == 1) {
      e.sum += record.outcome->value() * repeats;
    } else {
      const auto& values = record.outcome->values();
      e.sums.resize(values.size(), 0.0);
      for (std::size_t k = 0; k < values.size(); ++k) e.sums[k] += values[k] * repeats;
      e.violation_sum += record.outcome->violation() * repeats;
    }
    e.runs += repeats;
  } else {
    e.failed = true;
  }
  // Several objectives rank no single incumbent: pareto_front() is their answer.
  if (ranked && !e.failed && e.runs > 0 && objectives_ == 1) {
    ranked_all_.insert(ranking());
    if (e.runs >= qualifying_runs()) ranked_qualified_.insert(ranking());
  }
}

void Optimizer::queue_confirmation(const TrialRecord& record, const std::string& key) {
  if (confirmation_runs_ <= 1 || !record.outcome->ok() || objectives_ > 1) return;
  const double fraction = record.request.fidelity.frames_fraction;
  if (fraction != full_frames_fraction()) return;
  if (confirming_.contains(key)) return;
  const ConfigEstimate& e = estimates_.at(fraction).at(key);
  if (e.failed || e.runs >= confirmation_runs_) return;
  // Only a challenger: a config that would be the incumbent now, or beats it on its runs so far.
  // A race, in doubling stages (1, 2, 4, ... more runs): one that falls behind the incumbent
  // after a stage stops there, so most challengers cost a run or two, not k - 1.
  const ConfigEstimate* current = incumbent();
  if (current != &e && !(e.mean() < current->mean())) return;
  Fidelity fidelity = record.request.fidelity;
  fidelity.repeats = std::min(e.runs, confirmation_runs_ - e.runs);
  confirmations_.push_back({e.config, fidelity, -1, -1});
  confirming_.insert(key);
}

const ConfigEstimate* Optimizer::incumbent() const {
  const auto& ranked = ranked_qualified_.empty() ? ranked_all_ : ranked_qualified_;
  if (ranked.empty()) return nullptr;
  return &estimates_.at(full_frames_fraction()).at(std::get<2>(*ranked.begin()));
}

void Optimizer::set_confirmation_runs(int runs) {
  if (!trials_.empty()) throw std::logic_error("set_confirmation_runs after the first ask");
  if (runs < 1) throw std::invalid_argument("confirmation runs must be >= 1");
  if (runs > 1 && objectives_ > 1) {
    throw std::invalid_argument(
        "confirm_runs needs a single objective (it races one incumbent); several objectives "
        "have a front instead");
  }
  confirmation_runs_ = runs;
}

void Optimizer::set_objectives(std::size_t objectives) {
  if (!trials_.empty()) throw std::logic_error("set_objectives after the first ask");
  if (objectives < 1) throw std::invalid_argument("an optimiser needs at least one objective");
  if (objectives > 1 && !multi_objective()) {
    throw std::invalid_argument(
        "the " + std::string(kind()) + " optimiser minimises one objective and this study has " +
        std::to_string(objectives) +
        "; use kind: nsga2 or motpe (random and grid also take several objectives)");
  }
  if (objectives > 1 && confirmation_runs_ > 1) {
    throw std::invalid_argument(
        "confirm_runs needs a single objective (it races one incumbent); several objectives "
        "have a front instead");
  }
  objectives_ = objectives;
}

void Optimizer::replay(const std::vector<Event>& events) {
  if (!trials_.empty()) throw std::logic_error("replay needs a fresh optimiser");
  for (const auto& e : events) {
    if (e.kind == Event::Kind::kAsk) {
      const auto got = ask(e.count);
      if (got.size() != e.returned || (e.digest != 0 && digest_of(got) != e.digest)) {
        throw std::runtime_error(
            "replay diverged: ask(" + std::to_string(e.count) + ") gave " +
            std::to_string(got.size()) + " requests, the log " + std::to_string(e.returned) +
            " or other configs (other seed, search space or optimiser options?)");
      }
    } else {
      if (!e.outcome) throw std::invalid_argument("replay: a tell event without an outcome");
      tell(e.id, *e.outcome);
    }
  }
}

void Optimizer::set_fixed_fidelity(Fidelity fidelity) {
  if (!trials_.empty()) throw std::logic_error("set_fixed_fidelity after the first ask");
  if (fidelity.repeats < 1 ||
      !(fidelity.frames_fraction > 0.0 && fidelity.frames_fraction <= 1.0)) {
    throw std::invalid_argument("a fidelity needs repeats >= 1 and frames_fraction in (0, 1]");
  }
  fixed_fidelity_ = fidelity;
}

const TrialRecord* Optimizer::best() const {
  if (objectives_ > 1) return nullptr;
  const TrialRecord* best = nullptr;
  for (const auto& t : trials_) {
    if (!t.outcome || !t.outcome->ok()) continue;
    if (!best || t.request.fidelity.resource > best->request.fidelity.resource ||
        (t.request.fidelity.resource == best->request.fidelity.resource &&
         t.outcome->value() < best->outcome->value())) {
      best = &t;
    }
  }
  return best;
}

std::vector<const TrialRecord*> Optimizer::pareto_front() const {
  double resource = -std::numeric_limits<double>::infinity();
  for (const auto& t : trials_) {
    if (t.outcome && t.outcome->ok()) resource = std::max(resource, t.request.fidelity.resource);
  }
  std::vector<const TrialRecord*> candidates;
  std::vector<Evaluation> points;
  for (const auto& t : trials_) {
    if (!t.outcome || !t.outcome->ok() || t.request.fidelity.resource != resource) continue;
    candidates.push_back(&t);
    points.push_back({t.outcome->values(), t.outcome->violation()});
  }
  std::vector<const TrialRecord*> front;
  if (points.empty()) return front;
  const auto fronts = non_dominated_fronts(points);
  for (const std::size_t i : fronts.front()) front.push_back(candidates[i]);
  return front;
}

bool ranks_before(const TrialRecord& a, const TrialRecord& b) {
  const bool a_ok = a.outcome && a.outcome->ok();
  const bool b_ok = b.outcome && b.outcome->ok();
  if (a_ok != b_ok) return a_ok;
  if (a_ok && a.outcome->value() != b.outcome->value()) {
    return a.outcome->value() < b.outcome->value();
  }
  return a.request.id < b.request.id;
}

}  // namespace slamtune::optim
