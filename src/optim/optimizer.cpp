#include "optim/optimizer.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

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
  }
  return h;
}

}  // namespace

Outcome Outcome::success(double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument("an outcome value must be finite; tell a failure instead");
  }
  Outcome o;
  o.value_ = value;
  return o;
}

Outcome Outcome::failure(std::string cause) {
  Outcome o;
  o.cause_ = std::move(cause);
  return o;
}

double Outcome::value() const {
  if (!value_) throw std::logic_error("a failed outcome has no value");
  return *value_;
}

nlohmann::json to_json(const Event& event) {
  if (event.kind == Event::Kind::kAsk) {
    return {{"ask", event.count}, {"returned", event.returned}, {"digest", event.digest}};
  }
  nlohmann::json j = {{"tell", event.id}};
  if (event.outcome && event.outcome->ok()) {
    j["value"] = event.outcome->value();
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
      } else {
        e.outcome = Outcome::failure(j.value("failure", std::string()));
      }
    } else {
      throw std::invalid_argument("an event must have \"ask\" or \"tell\": " + j.dump());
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
  if (n > 0 && !finished()) {
    const TrialId first = trials_.size();
    auto proposals = propose(n, first);
    if (proposals.size() > n) throw std::logic_error("optimiser proposed more than asked");
    for (auto& p : proposals) {
      TrialRequest r{trials_.size(), std::move(p.config), p.fidelity, p.group, p.stage};
      trials_.push_back({r, std::nullopt});
      requests.push_back(std::move(r));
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
  record.outcome = outcome;
  --outstanding_;
  events_.push_back({Event::Kind::kTell, 0, 0, 0, id, outcome});
  observe(record);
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
