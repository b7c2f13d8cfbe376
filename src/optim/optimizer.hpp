#pragma once
// The ask/tell interface every optimiser implements. An optimiser proposes configs (ask) and
// learns their outcomes (tell); it knows nothing about processes, files or storage, so the
// study layer decides how and where trials run and how many run at once.
//
// Contract
// - Objective values are minimised (ATE: lower is better). A failure carries no number.
// - Several objectives (issue 34): set_objectives(m) before the first ask, then every success
//   told carries m values (Outcome::of_objectives), each minimised, and may carry a constraint
//   violation (> 0: infeasible, by how much). Only optimisers built for it accept m > 1 or a
//   violation (nsga2, motpe; random and grid, which ignore values); the others refuse. With
//   m > 1 there is no single best: incumbent() and best() are nullptr, pareto_front() is the
//   answer. A single-objective study tells and logs exactly what it did before.
// - ask(n) returns at most n new requests. It returns fewer, possibly none, when the optimiser
//   must first learn outstanding outcomes (the GA's generation, a Hyperband rung) or when it is
//   finished(); it never returns none while nothing is outstanding and it is not finished.
// - Trial ids are 0, 1, 2, ... in the order of asking.
// - Deterministic: the same space, options and seed, with the same sequence of ask(n) and
//   tell(id, outcome) calls, give the same requests.
// - Resuming: replay. events() is that sequence; a new optimiser built with the same space,
//   options and seed reaches the same state through replay(events) (which checks every
//   replayed request against the recorded one). Outstanding requests (asked, not told) are
//   outstanding again after the replay, with the same ids: run them and tell.
// - Noise: one run of a noisy objective can be lucky, and the lowest single value then sticks
//   as the answer however long the search runs. incumbent() is the config with the lowest
//   mean over all its runs; with set_confirmation_runs(k > 1), a config whose runs so far beat
//   the incumbent is re-run (confirming trials, paid from the budget like any other) in doubling
//   stages while it stays ahead, until it has k runs, and only configs with k runs can be the
//   incumbent. This is the intensification of SMAC (Hutter et al. 2011) in a simple form: a
//   challenger must hold up on fresh runs, and one that falls behind stops early.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "core/config.hpp"
#include "core/search_space.hpp"

namespace slamtune::optim {

using TrialId = std::uint64_t;

// How much of the objective a trial is worth evaluating: the Hyperband resource.
struct Fidelity {
  // The resource in the optimiser's own units (Hyperband's r_i; 1 for single-fidelity).
  double resource = 1.0;
  // Runs of the same config to average into the one outcome told.
  int repeats = 1;
  // Fraction of the sequence to run, as a prefix: ceil(frames_fraction * frames) frames.
  double frames_fraction = 1.0;

  bool operator==(const Fidelity&) const = default;
};

struct TrialRequest {
  TrialId id = 0;
  Config config;
  Fidelity fidelity;
  // Where in the algorithm the trial belongs, for reports: GA generation or Hyperband bracket
  // (0-based), and Hyperband rung; -1 when not applicable.
  int group = -1;
  int stage = -1;
  // A re-run of an earlier config to confirm it before it may become the incumbent; not the
  // search's own proposal (its outcome refines the config's mean, the search never sees it).
  bool confirms = false;
};

// The outcome of a trial: its objective values (one, or one per objective), or a failure (with
// an optional cause) that is not a number.
class Outcome {
 public:
  static Outcome success(double value);  // throws std::invalid_argument for NaN/inf
  // Several objectives, each minimised, and the total constraint violation (0: feasible; how
  // far beyond its bounds otherwise). Throws std::invalid_argument for no value, a non-finite
  // one, or a violation that is negative or not finite.
  static Outcome of_objectives(std::vector<double> values, double violation = 0.0);
  static Outcome failure(std::string cause = {});

  bool ok() const { return !values_.empty(); }
  // The one objective's value; throws std::logic_error for a failure or several objectives.
  double value() const;
  // Every objective's value; throws std::logic_error for a failure.
  const std::vector<double>& values() const;
  std::size_t objectives() const { return values_.size(); }
  double violation() const { return violation_; }
  bool feasible() const { return violation_ == 0.0; }
  const std::string& cause() const { return cause_; }
  bool operator==(const Outcome&) const = default;

 private:
  std::vector<double> values_;  // empty: a failure
  double violation_ = 0.0;
  std::string cause_;
};

struct TrialRecord {
  TrialRequest request;
  std::optional<Outcome> outcome;  // empty while outstanding
};

// What all told runs of one config at one frames fraction say: the trials' values pooled,
// each weighted by its repeats (a trial's value is already the mean of its repeats).
struct ConfigEstimate {
  Config config;
  double frames_fraction = 1.0;
  double sum = 0.0;     // sum of value * repeats over the successful trials
  int runs = 0;         // successful runs pooled
  bool failed = false;  // some trial of this config failed: it is never the incumbent
  TrialId first = 0;    // its first trial, for deterministic ties
  // Several objectives: sums[k] of objective k's value * repeats, and of the violation.
  std::vector<double> sums;
  double violation_sum = 0.0;
  double mean() const { return sum / runs; }
  double mean_of(std::size_t objective) const { return sums.at(objective) / runs; }
};

// One ask or tell, in order: the replay log.
struct Event {
  enum class Kind { kAsk, kTell };
  Kind kind = Kind::kAsk;
  std::size_t count = 0;     // kAsk: n asked for
  std::size_t returned = 0;  // kAsk: requests returned
  std::uint64_t digest = 0;  // kAsk: fingerprint of the returned requests (configs, fidelities)
  TrialId id = 0;            // kTell
  std::optional<Outcome> outcome;  // kTell
};

nlohmann::json to_json(const Event& event);
nlohmann::json to_json(const std::vector<Event>& events);
std::vector<Event> events_from_json(const nlohmann::json& json);  // throws std::invalid_argument

class Optimizer {
 public:
  explicit Optimizer(SearchSpace space);
  virtual ~Optimizer() = default;
  Optimizer(const Optimizer&) = delete;
  Optimizer& operator=(const Optimizer&) = delete;

  virtual std::string_view kind() const = 0;
  // No request will come any more: the search is done (grid exhausted, last generation or
  // bracket done) and no confirming re-run is queued or could still be triggered.
  bool finished() const;

  std::vector<TrialRequest> ask(std::size_t n);
  // Throws std::invalid_argument for an unknown id or an id told before.
  void tell(TrialId id, const Outcome& outcome);

  // Replays a log recorded by events() into this fresh optimiser; throws std::runtime_error when
  // a replayed ask returns other requests than recorded (other seed, space or options): the
  // digest of every ask is compared.
  void replay(const std::vector<Event>& events);

  const SearchSpace& space() const { return space_; }
  const std::vector<TrialRecord>& trials() const { return trials_; }
  const std::vector<Event>& events() const { return events_; }
  std::size_t outstanding() const { return outstanding_; }
  // How many requests ask() can give now that no outcome still to come would change: the rest
  // of a GA generation, the grid's remaining points. A driver may queue them all at once and
  // the search is the same as asked one at a time. 0 where a request may depend on the
  // outcomes outstanding (random, TPE's constant liar, Hyperband's rungs: those are asked as
  // slots free up), and whenever confirmation runs are on, since a tell can then queue a
  // re-run that goes before the search's next proposal.
  std::size_t proposals_independent_of_outcomes() const;
  // The successful trial with the lowest value among those at the highest resource that has a
  // success (lower resources are not comparable); nullptr before any success.
  const TrialRecord* best() const;
  // The config this optimiser hands out now, noise-aware: among successful configs at the full
  // frames fraction, the lowest mean over their runs, where only configs with qualifying_runs()
  // runs count once one has them. nullptr before any success at full fidelity.
  const ConfigEstimate* incumbent() const;
  // The non-dominated successful trials (constraint domination: a feasible trial beats an
  // infeasible one, and of two infeasible ones the smaller violation wins) among those at the
  // highest resource that has a success, in trial order; ties and duplicates all belong.
  std::vector<const TrialRecord*> pareto_front() const;
  // Every config's pooled estimate, by frames fraction then config_key.
  const std::map<double, std::map<std::string, ConfigEstimate>>& estimates() const {
    return estimates_;
  }

  // Runs a config needs before it can be the incumbent (1: no confirmation). Set before the
  // first ask; only optimisers whose search tolerates interleaved re-runs offer it (factory).
  void set_confirmation_runs(int runs);
  int confirmation_runs() const { return confirmation_runs_; }
  // Runs that make a config a candidate for incumbent: the confirmation runs when set, else
  // what the search itself gives its fully evaluated configs (Hyperband's top rung).
  int qualifying_runs() const {
    return confirmation_runs_ > 1 ? confirmation_runs_ : full_evaluation_runs();
  }

  // Objectives every success carries (1 unless set). Set before the first ask; m > 1 throws
  // std::invalid_argument for an optimiser of one objective, naming those that take several,
  // and for one with confirmation runs (a confirmation races a single incumbent).
  void set_objectives(std::size_t objectives);
  std::size_t objectives() const { return objectives_; }
  // Whether it accepts several objectives and constraint violations.
  virtual bool multi_objective() const { return false; }

  // Single-fidelity optimisers (grid, random, ga, tpe) run every trial at this fidelity, e.g.
  // 3 repeats averaged; Hyperband and BOHB set their own per rung. Set before the first ask.
  void set_fixed_fidelity(Fidelity fidelity);
  const Fidelity& fixed_fidelity() const { return fixed_fidelity_; }

 protected:
  // A request without its id: the base class numbers requests in order.
  struct Proposal {
    Config config;
    Fidelity fidelity;
    int group = -1;
    int stage = -1;
  };
  // The search has nothing more to propose (grid exhausted, last generation or bracket done).
  virtual bool search_finished() const = 0;
  // Up to n proposals; the first gets id `first_id`, the next first_id + 1, ...
  virtual std::vector<Proposal> propose(std::size_t n, TrialId first_id) = 0;
  // The record of a trial the search proposed, just told (its outcome is set). Confirming
  // re-runs are not passed here; they show in estimates().
  virtual void observe(const TrialRecord& record) = 0;
  // The frames fraction at which trials measure the objective itself (prefixes do not).
  virtual double full_frames_fraction() const { return fixed_fidelity_.frames_fraction; }
  // Runs the search gives the configs it evaluates fully, e.g. the repeats of the top rung.
  virtual int full_evaluation_runs() const { return 1; }
  // proposals_independent_of_outcomes() as the search itself sees it (confirmations aside).
  virtual std::size_t search_proposals_independent_of_outcomes() const { return 0; }

 private:
  SearchSpace space_;
  std::vector<TrialRecord> trials_;
  std::vector<Event> events_;
  std::size_t outstanding_ = 0;
  Fidelity fixed_fidelity_;
  std::size_t objectives_ = 1;

  // `key` is config_key of the record's config.
  void pool(const TrialRecord& record, const std::string& key);
  void queue_confirmation(const TrialRecord& record, const std::string& key);
  std::map<double, std::map<std::string, ConfigEstimate>> estimates_;
  // Successful full-fidelity configs ranked by (mean, first trial), all and those with
  // qualifying_runs(): the incumbent is the front of one, kept in order as means change.
  using RankKey = std::tuple<double, TrialId, std::string>;
  std::set<RankKey> ranked_all_;
  std::set<RankKey> ranked_qualified_;
  int confirmation_runs_ = 1;
  std::deque<Proposal> confirmations_;  // queued, not asked yet
  std::set<std::string> confirming_;    // config keys with a queued or outstanding re-run
};

// Orders outcomes for ranking: successes by value, then failures; ties by trial id, so every
// ranking is deterministic.
bool ranks_before(const TrialRecord& a, const TrialRecord& b);

}  // namespace slamtune::optim
