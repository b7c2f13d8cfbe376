// What every optimiser shares: determinism, replay for resuming, failures as outcomes, the
// factory's file:line errors, and TPE/BOHB steering away from a failing region.
#include "optim/optimizer.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/input_error.hpp"
#include "optim/bohb.hpp"
#include "optim/factory.hpp"
#include "optim/genetic_algorithm.hpp"
#include "optim/tpe.hpp"

namespace slamtune::optim {
namespace {

SearchSpace mixed_space() {
  return SearchSpace({Parameter::range("x", ParamType::kFloat, 0.01, 1, true),
                      Parameter::thesis("n", ParamType::kInt, ParamValue{std::int64_t{10}}),
                      Parameter::categorical("mode", {"a", "b", "c"}), Parameter::boolean("flag")});
}

double objective(const Config& c) {
  const double x = std::log10(std::get<double>(c.at("x"))) + 1.0;  // best at x = 0.1
  const double n = static_cast<double>(std::get<std::int64_t>(c.at("n")) - 12) / 10.0;
  return x * x + n * n + (std::get<std::string>(c.at("mode")) == "b" ? 0.0 : 0.3) +
         (std::get<bool>(c.at("flag")) ? 0.1 : 0.0);
}

// Fails for large n: a whole region of the space that crashes the system.
bool fails(const Config& c) {
  return std::get<std::int64_t>(c.at("n")) >= 16;
}

std::unique_ptr<Optimizer> make(const std::string& yaml, std::uint64_t seed = 7) {
  return make_optimizer(YAML::Load(yaml), "study.yaml", mixed_space(), seed);
}

// Drives an optimiser in batches of 3 for `rounds` asks.
void drive(Optimizer& o, int rounds) {
  for (int k = 0; k < rounds && !o.finished(); ++k) {
    for (const auto& r : o.ask(3)) {
      o.tell(r.id,
             fails(r.config) ? Outcome::failure("crash") : Outcome::success(objective(r.config)));
    }
  }
}

const std::vector<std::string> kAllKinds = {"{kind: grid}",
                                            "{kind: random}",
                                            "{kind: ga, population: 12, generations: 4}",
                                            "{kind: hyperband, max_resource: 9}",
                                            "{kind: tpe, n_startup: 5}",
                                            "{kind: bohb, max_resource: 9, iterations: 0}",
                                            "{kind: tpe, n_startup: 5, confirm_runs: 3}",
                                            "{kind: bohb, max_resource: 1, iterations: 0, "
                                            "confirm_runs: 3}"};

TEST(Optimizer, EveryKindIsDeterministicAndResumesByReplay) {
  for (const auto& yaml : kAllKinds) {
    auto a = make(yaml);
    drive(*a, 25);
    // Leave requests outstanding, as a killed study would.
    const auto pending = a->ask(2);
    // JSON round trip of the log, as storage would keep it.
    const auto log = events_from_json(nlohmann::json::parse(to_json(a->events()).dump()));
    auto b = make(yaml);
    b->replay(log);
    ASSERT_EQ(b->trials().size(), a->trials().size()) << yaml;
    EXPECT_EQ(b->outstanding(), pending.size()) << yaml;
    for (std::size_t i = 0; i < a->trials().size(); ++i) {
      EXPECT_EQ(a->trials()[i].request.config, b->trials()[i].request.config) << yaml;
      EXPECT_EQ(a->trials()[i].request.fidelity, b->trials()[i].request.fidelity) << yaml;
      EXPECT_EQ(a->trials()[i].request.confirms, b->trials()[i].request.confirms) << yaml;
    }
    // Both continue identically after the outstanding ones are told.
    for (const auto& r : pending) {
      a->tell(r.id, Outcome::success(objective(r.config)));
      b->tell(r.id, Outcome::success(objective(r.config)));
    }
    const auto na = a->ask(4);
    const auto nb = b->ask(4);
    ASSERT_EQ(na.size(), nb.size()) << yaml;
    for (std::size_t i = 0; i < na.size(); ++i) EXPECT_EQ(na[i].config, nb[i].config) << yaml;
    // Another seed gives another search (grid has no randomness).
    if (yaml != "{kind: grid}") {
      auto c = make(yaml, 8);
      drive(*c, 25);
      bool differs = false;
      for (std::size_t i = 0; i < std::min(c->trials().size(), a->trials().size()); ++i) {
        differs = differs || c->trials()[i].request.config != a->trials()[i].request.config;
      }
      EXPECT_TRUE(differs) << yaml;
    }
  }
}

TEST(Optimizer, ReplayWithAnotherSeedIsDetected) {
  auto a = make("{kind: tpe}");
  drive(*a, 10);
  auto b = make("{kind: tpe}", 99);
  EXPECT_THROW(b->replay(a->events()), std::runtime_error);
}

TEST(Optimizer, TellChecksIdsAndFailuresAreNotNumbers) {
  auto o = make("{kind: random}");
  const auto r = o->ask(2);
  EXPECT_THROW(o->tell(17, Outcome::success(1.0)), std::invalid_argument);
  o->tell(r[0].id, Outcome::failure("timeout"));
  EXPECT_THROW(o->tell(r[0].id, Outcome::success(1.0)), std::invalid_argument);
  EXPECT_FALSE(o->trials()[0].outcome->ok());
  EXPECT_EQ(o->trials()[0].outcome->cause(), "timeout");
  EXPECT_THROW((void)o->trials()[0].outcome->value(), std::logic_error);
  EXPECT_THROW(Outcome::success(std::nan("")), std::invalid_argument);
  EXPECT_EQ(o->best(), nullptr);  // a failure is never the best
  o->tell(r[1].id, Outcome::success(2.5));
  ASSERT_NE(o->best(), nullptr);
  EXPECT_EQ(o->best()->request.id, r[1].id);
}

TEST(Optimizer, FixedFidelityAppliesToSingleFidelityKinds) {
  auto o = make("{kind: ga, population: 8, generations: 2, repeats: 3}");
  for (const auto& r : o->ask(8)) EXPECT_EQ(r.fidelity.repeats, 3);
  auto t = make("{kind: tpe, repeats: 2}");
  EXPECT_EQ(t->ask(1)[0].fidelity.repeats, 2);
}

void expect_factory_error(const std::string& yaml, std::size_t line, const std::string& fragment) {
  try {
    make(yaml);
    FAIL() << "no error for " << yaml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "study.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Factory, UnknownKindsKeysAndBadValuesNameTheLine) {
  expect_factory_error("{kind: annealing}", 1, "unknown kind");
  expect_factory_error("kind: ga\npopulation: 200\ngenerations: 15\ncolour: red\n", 4,
                       "unknown key 'colour'");
  expect_factory_error("kind: ga\npopulation: 30\n", 2, "multiple of 4");
  expect_factory_error("kind: ga\n\ngenerations: many\n", 3, "whole number");
  expect_factory_error("kind: hyperband\nresource: epochs\n", 2, "unknown resource");
  expect_factory_error("kind: hyperband\neta: 1\n", 1, "eta");
  expect_factory_error("kind: tpe\ngamma: 2\n", 1, "gamma");
  expect_factory_error("{population: 3}", 1, "kind");
  expect_factory_error("kind: grid\neta: 3\n", 2, "unknown key 'eta'");
  // Confirmation runs only where the search tolerates re-runs between its own trials.
  expect_factory_error("kind: ga\npopulation: 8\nconfirm_runs: 3\n", 3,
                       "unknown key 'confirm_runs'");
  expect_factory_error("kind: grid\nconfirm_runs: 3\n", 2, "unknown key 'confirm_runs'");
  expect_factory_error("kind: bohb\nconfirm_runs: 0\n", 2, "whole number >= 1");
  EXPECT_EQ(make("{kind: bohb, confirm_runs: 3}")->confirmation_runs(), 3);
  EXPECT_EQ(make("{kind: random, confirm_runs: 2}")->confirmation_runs(), 2);
  EXPECT_EQ(make("{kind: tpe}")->confirmation_runs(), 1);
  for (const auto& kind : optimizer_kinds()) EXPECT_EQ(make("{kind: " + kind + "}")->kind(), kind);
}

// Failure-awareness: after the start, TPE and BOHB propose far fewer configs in the failing
// region (n >= 16) than uniform sampling would.
TEST(FailureAwareness, TpeAndBohbAvoidARegionThatFails) {
  // The space outlives the reference into it (a temporary's values dangled: AddressSanitizer).
  const auto space = mixed_space();
  const auto& n_values = space.find("n")->values();
  const double region = static_cast<double>(std::count_if(
                            n_values.begin(), n_values.end(),
                            [](const ParamValue& v) { return std::get<std::int64_t>(v) >= 16; })) /
                        static_cast<double>(n_values.size());
  ASSERT_GT(region, 0.3);
  for (const std::string yaml : {"{kind: tpe}", "{kind: bohb, max_resource: 3, iterations: 0}"}) {
    std::size_t late = 0;
    std::size_t late_failed = 0;
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      auto o = make(yaml, seed);
      for (int k = 0; k < 150 && !o->finished(); ++k) {
        for (const auto& r : o->ask(1)) {
          const bool failed = fails(r.config);
          if (r.id >= 50) {
            ++late;
            late_failed += failed;
          }
          o->tell(r.id, failed ? Outcome::failure("crash") : Outcome::success(objective(r.config)));
        }
      }
    }
    const double rate = static_cast<double>(late_failed) / static_cast<double>(late);
    std::printf("%s: %.1f %% of late trials in the failing region (uniform: %.1f %%)\n",
                yaml.c_str(), 100 * rate, 100 * region);
    EXPECT_LT(rate, region / 2) << yaml;
  }
}

}  // namespace
}  // namespace slamtune::optim
