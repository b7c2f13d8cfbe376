#include "optim/factory.hpp"

#include <yaml-cpp/yaml.h>

#include <fmt/format.h>
#include <algorithm>
#include <set>
#include <stdexcept>

#include "core/input_error.hpp"
#include "core/parse_number.hpp"
#include "optim/bohb.hpp"
#include "optim/genetic_algorithm.hpp"
#include "optim/grid_search.hpp"
#include "optim/hyperband.hpp"
#include "optim/motpe.hpp"
#include "optim/nsga2.hpp"
#include "optim/random_search.hpp"
#include "optim/tpe.hpp"

namespace slamtune::optim {
namespace {

std::size_t line_of(const YAML::Node& node) {
  const auto mark = node.Mark();
  return mark.line >= 0 ? static_cast<std::size_t>(mark.line) + 1 : 0;
}

// Reads the keys of one optimizer node, remembering which were used, so that a key no
// optimiser reads is reported instead of silently ignored.
class Keys {
 public:
  Keys(const YAML::Node& node, const std::string& source, std::string kind)
      : node_(node), source_(source), kind_(std::move(kind)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const {
    throw InputError(source_, line_of(at), "optimizer " + kind_ + ": " + message);
  }

  YAML::Node get(const char* key) {
    allowed_.insert(key);
    return node_[key];
  }

  std::size_t count(const char* key, std::size_t fallback, std::size_t min = 0) {
    const auto n = get(key);
    if (!n) return fallback;
    const auto v = n.IsScalar() ? parse_int64(n.Scalar()) : std::nullopt;
    if (!v || *v < static_cast<std::int64_t>(min)) {
      fail(n, fmt::format("{} must be a whole number >= {}, got '{}'", key, min,
                          n.IsScalar() ? n.Scalar() : "a non-scalar"));
    }
    return static_cast<std::size_t>(*v);
  }

  double number(const char* key, double fallback) {
    const auto n = get(key);
    if (!n) return fallback;
    const auto v = n.IsScalar() ? parse_finite_double(n.Scalar()) : std::nullopt;
    if (!v) fail(n, fmt::format("{} must be a number, got '{}'", key, n.Scalar()));
    return *v;
  }

  bool flag(const char* key, bool fallback) {
    const auto n = get(key);
    if (!n) return fallback;
    if (n.Scalar() == "true") return true;
    if (n.Scalar() == "false") return false;
    fail(n, fmt::format("{} must be true or false, got '{}'", key, n.Scalar()));
  }

  std::string text(const char* key, const std::string& fallback) {
    const auto n = get(key);
    if (!n) return fallback;
    if (!n.IsScalar()) fail(n, fmt::format("{} must be a word", key));
    return n.Scalar();
  }

  // After all reads: any key not read is unknown.
  void check_unknown() const {
    for (const auto& kv : node_) {
      const auto key = kv.first.Scalar();
      if (!allowed_.contains(key)) {
        std::string known;
        for (const auto& k : allowed_) known += (known.empty() ? "" : ", ") + k;
        fail(kv.first, fmt::format("unknown key '{}' (known: {})", key, known));
      }
    }
  }

 private:
  const YAML::Node& node_;
  const std::string& source_;
  std::string kind_;
  std::set<std::string> allowed_{"kind", "seed"};
};

// `repeats:` for the single-fidelity kinds: every trial averages that many runs.
void read_fixed_fidelity(Keys& keys, Optimizer& optimizer) {
  Fidelity f;
  f.repeats = static_cast<int>(keys.count("repeats", 1, 1));
  optimizer.set_fixed_fidelity(f);
}

// `confirm_runs:` for the kinds whose search tolerates re-runs between its own trials: a config
// needs that many runs before it can be the incumbent (1 = the lowest mean, no re-runs). Not for
// grid (a fixed order) or the GA (the thesis's procedure, generation by generation).
void read_confirmation(Keys& keys, Optimizer& optimizer) {
  optimizer.set_confirmation_runs(static_cast<int>(keys.count("confirm_runs", 1, 1)));
}

HyperbandOptions read_hyperband(Keys& keys) {
  HyperbandOptions o;
  o.max_resource = keys.number("max_resource", o.max_resource);
  o.eta = keys.number("eta", o.eta);
  const auto resource = keys.text("resource", std::string(to_string(o.resource)));
  const auto kind = resource_kind_from_string(resource);
  if (!kind) {
    keys.fail(keys.get("resource"),
              fmt::format("unknown resource '{}' (repeats, frames or both)", resource));
  }
  o.resource = *kind;
  o.max_repeats = static_cast<int>(keys.count("max_repeats", 3, 1));
  o.iterations = keys.count("iterations", o.iterations);
  return o;
}

GeneticOptions read_ga(Keys& keys) {
  GeneticOptions o;
  o.population = keys.count("population", o.population, 4);
  o.generations = keys.count("generations", o.generations, 1);
  o.mutation_rate = keys.number("mutation_rate", o.mutation_rate);
  o.reevaluate_parents = keys.flag("reevaluate_parents", o.reevaluate_parents);
  if (o.population % 4 != 0) {
    keys.fail(keys.get("population"), "population must be a multiple of 4 (pairs of halves)");
  }
  return o;
}

Nsga2Options read_nsga2(Keys& keys) {
  Nsga2Options o;
  o.population = keys.count("population", o.population, 4);
  o.generations = keys.count("generations", o.generations, 1);
  o.crossover_probability = keys.number("crossover_probability", o.crossover_probability);
  o.crossover_eta = keys.number("crossover_eta", o.crossover_eta);
  o.mutation_probability = keys.number("mutation_probability", o.mutation_probability);
  o.mutation_eta = keys.number("mutation_eta", o.mutation_eta);
  if (o.population % 2 != 0) {
    keys.fail(keys.get("population"), "population must be even (children come in pairs)");
  }
  return o;
}

// TPE's keys, over `o`'s defaults (MO-TPE has its own).
TpeOptions read_tpe(Keys& keys, TpeOptions o) {
  o.n_startup = keys.count("n_startup", o.n_startup);
  o.gamma = keys.number("gamma", o.gamma);
  o.max_good = keys.count("max_good", o.max_good, 1);
  o.n_candidates = keys.count("n_candidates", o.n_candidates, 1);
  o.prior_weight = keys.number("prior_weight", o.prior_weight);
  o.constant_liar = keys.flag("constant_liar", o.constant_liar);
  o.bins = keys.count("bins", o.bins, 8);
  o.exact_limit = keys.count("exact_limit", o.exact_limit);
  return o;
}

BohbOptions read_bohb(Keys& keys) {
  BohbOptions o;
  o.hyperband = read_hyperband(keys);
  o.top_fraction = keys.number("top_fraction", o.top_fraction);
  o.random_fraction = keys.number("random_fraction", o.random_fraction);
  o.n_samples = keys.count("n_samples", o.n_samples, 1);
  o.bandwidth_factor = keys.number("bandwidth_factor", o.bandwidth_factor);
  o.min_bandwidth = keys.number("min_bandwidth", o.min_bandwidth);
  o.min_points = keys.count("min_points", o.min_points);
  o.max_kde_points = keys.count("max_kde_points", o.max_kde_points, 2);
  return o;
}

}  // namespace

const std::vector<std::string>& optimizer_kinds() {
  static const std::vector<std::string> kinds = {"grid", "random", "ga",    "hyperband",
                                                 "tpe",  "bohb",   "nsga2", "motpe"};
  return kinds;
}

std::unique_ptr<Optimizer> make_optimizer(const YAML::Node& node, const std::string& source,
                                          SearchSpace space, std::uint64_t seed,
                                          std::size_t objectives) {
  if (!node.IsMap() || !node["kind"]) {
    throw InputError(source, line_of(node),
                     "optimizer must be a mapping with a kind (grid, random, ga, hyperband, tpe, "
                     "bohb, nsga2 or motpe), e.g. optimizer: {kind: ga, population: 200, "
                     "generations: 15}");
  }
  const std::string kind = node["kind"].Scalar();
  Keys keys(node, source, kind);
  const auto& kinds = optimizer_kinds();
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
    keys.fail(node["kind"],
              "unknown kind (grid, random, ga, hyperband, tpe, bohb, nsga2 or motpe)");
  }
  seed = keys.count("seed", seed);
  // Before any option is read: a single-objective kind in a multi-objective study is refused
  // at its kind, with the kinds that take several objectives.
  const auto refuse_single = [&](const char* instead) {
    if (objectives > 1) {
      keys.fail(node["kind"],
                fmt::format("optimises one objective and this study has {}; use kind: {} "
                            "(random and grid also take several objectives)",
                            objectives, instead));
    }
  };

  try {
    std::unique_ptr<Optimizer> optimizer;
    if (kind == "grid") {
      optimizer = std::make_unique<GridSearch>(std::move(space));
    } else if (kind == "random") {
      optimizer = std::make_unique<RandomSearch>(std::move(space), seed);
    } else if (kind == "ga") {
      refuse_single("nsga2, the GA's multi-objective form");
      optimizer = std::make_unique<GeneticAlgorithm>(std::move(space), read_ga(keys), seed);
    } else if (kind == "hyperband") {
      refuse_single("nsga2 or motpe (no multi-fidelity optimiser takes several objectives yet)");
      optimizer = std::make_unique<Hyperband>(std::move(space), read_hyperband(keys), seed);
    } else if (kind == "tpe") {
      refuse_single("motpe, TPE's multi-objective form");
      optimizer = std::make_unique<Tpe>(std::move(space), read_tpe(keys, TpeOptions{}), seed);
    } else if (kind == "nsga2") {
      optimizer = std::make_unique<Nsga2>(std::move(space), read_nsga2(keys), seed);
    } else if (kind == "motpe") {
      optimizer =
          std::make_unique<MoTpe>(std::move(space), read_tpe(keys, motpe_default_options()), seed);
    } else {
      refuse_single("nsga2 or motpe (no multi-fidelity optimiser takes several objectives yet)");
      optimizer = std::make_unique<Bohb>(std::move(space), read_bohb(keys), seed);
    }
    // repeats: for the single-fidelity kinds; confirm_runs: for those whose search tolerates
    // re-runs between its own trials (not grid's fixed order, the GAs' generations or MO-TPE).
    const bool multi_fidelity = kind == "hyperband" || kind == "bohb";
    if (!multi_fidelity) read_fixed_fidelity(keys, *optimizer);
    if (kind == "random" || kind == "tpe" || multi_fidelity) read_confirmation(keys, *optimizer);
    keys.check_unknown();
    optimizer->set_objectives(objectives);
    return optimizer;
  } catch (const std::invalid_argument& e) {
    keys.fail(node, e.what());
  }
}

}  // namespace slamtune::optim
