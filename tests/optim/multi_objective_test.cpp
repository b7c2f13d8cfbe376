// Several objectives behind the ask/tell interface (issue 34): the vector tell and its log,
// refusals, NSGA-II and MO-TPE (determinism, replay, constraints, failures, the good group),
// random and grid with vector values, and the test problems' known fronts.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/input_error.hpp"
#include "optim/factory.hpp"
#include "optim/motpe.hpp"
#include "optim/multi_objective_benchmarks.hpp"
#include "optim/nsga2.hpp"
#include "optim/pareto.hpp"
#include "optim/random_search.hpp"

namespace slamtune::optim {
namespace {

SearchSpace mixed_space() {
  return SearchSpace({Parameter::range("x", ParamType::kFloat, 0.0, 1.0),
                      Parameter::range("y", ParamType::kFloat, 0.01, 1, true),
                      Parameter::thesis("n", ParamType::kInt, ParamValue{std::int64_t{10}}),
                      Parameter::categorical("mode", {"a", "b", "c"}), Parameter::boolean("flag")});
}

// Accuracy against speed: a trade-off along x, the rest only adds to the first objective;
// n >= 16 fails and x < 0.2 violates a constraint (by how far).
Outcome two_objectives(const Config& c) {
  if (std::get<std::int64_t>(c.at("n")) >= 16) return Outcome::failure("crash");
  const double x = std::get<double>(c.at("x"));
  const double y = std::log10(std::get<double>(c.at("y"))) + 1.0;
  const double n = static_cast<double>(std::get<std::int64_t>(c.at("n")) - 12) / 10.0;
  const double rest = y * y + n * n + (std::get<std::string>(c.at("mode")) == "b" ? 0.0 : 0.3) +
                      (std::get<bool>(c.at("flag")) ? 0.1 : 0.0);
  return Outcome::of_objectives({x + rest, 1.0 - std::sqrt(x) + rest}, std::max(0.0, 0.2 - x));
}

std::unique_ptr<Optimizer> make(const std::string& yaml, std::uint64_t seed = 7) {
  return make_optimizer(YAML::Load(yaml), "study.yaml", mixed_space(), seed, 2);
}

void drive(Optimizer& o, int rounds) {
  for (int k = 0; k < rounds && !o.finished(); ++k) {
    for (const auto& r : o.ask(3)) o.tell(r.id, two_objectives(r.config));
  }
}

const std::vector<std::string> kMultiKinds = {"{kind: nsga2, population: 12, generations: 5}",
                                              "{kind: motpe, n_startup: 6}", "{kind: random}",
                                              "{kind: grid}"};

TEST(MultiObjective, OutcomeOfObjectives) {
  const auto o = Outcome::of_objectives({1.0, 2.0}, 0.5);
  EXPECT_TRUE(o.ok());
  EXPECT_EQ(o.values(), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(o.violation(), 0.5);
  EXPECT_FALSE(o.feasible());
  EXPECT_THROW((void)o.value(), std::logic_error);  // no single value
  EXPECT_DOUBLE_EQ(Outcome::of_objectives({3.0}).value(), 3.0);
  EXPECT_THROW(Outcome::of_objectives({}), std::invalid_argument);
  EXPECT_THROW(Outcome::of_objectives({1.0, NAN}), std::invalid_argument);
  EXPECT_THROW(Outcome::of_objectives({1.0}, -1.0), std::invalid_argument);
  EXPECT_THROW((void)Outcome::failure("x").values(), std::logic_error);
}

TEST(MultiObjective, EventLogKeepsSingleValuesAndAddsVectors) {
  Event single{Event::Kind::kTell, 0, 0, 0, 3, Outcome::success(1.5)};
  EXPECT_EQ(to_json(single), (nlohmann::json{{"tell", 3}, {"value", 1.5}}));
  Event vector{Event::Kind::kTell, 0, 0, 0, 4, Outcome::of_objectives({1.5, 2.5}, 0.25)};
  EXPECT_EQ(to_json(vector),
            (nlohmann::json{{"tell", 4}, {"values", {1.5, 2.5}}, {"violation", 0.25}}));
  Event feasible{Event::Kind::kTell, 0, 0, 0, 5, Outcome::of_objectives({1.5, 2.5})};
  EXPECT_FALSE(to_json(feasible).contains("violation"));
  const auto back = events_from_json(to_json(std::vector<Event>{single, vector, feasible}));
  EXPECT_EQ(back[0].outcome, single.outcome);
  EXPECT_EQ(back[1].outcome, vector.outcome);
  EXPECT_EQ(back[2].outcome, feasible.outcome);
}

TEST(MultiObjective, SingleObjectiveKindsAreRefusedWithWhatToUse) {
  const std::pair<const char*, const char*> cases[] = {
      {"{kind: ga}", "nsga2"},
      {"{kind: tpe}", "motpe"},
      {"{kind: hyperband, max_resource: 9}", "nsga2 or motpe"},
      {"{kind: bohb, max_resource: 9}", "nsga2 or motpe"},
  };
  for (const auto& [yaml, instead] : cases) {
    try {
      make(std::string("\n") + yaml);
      ADD_FAILURE() << yaml << " was accepted for two objectives";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("study.yaml:2"), std::string::npos) << what;
      EXPECT_NE(what.find("optimises one objective and this study has 2"), std::string::npos)
          << what;
      EXPECT_NE(what.find(std::string("use kind: ") + instead), std::string::npos) << what;
    }
  }
  // confirm_runs races one incumbent: refused with several objectives.
  EXPECT_THROW(make("{kind: random, confirm_runs: 3}"), InputError);
  // The same kinds still build for one objective.
  EXPECT_NO_THROW(make_optimizer(YAML::Load("{kind: tpe}"), "s.yaml", mixed_space(), 1, 1));
  // And directly, without the factory.
  Tpe tpe(mixed_space(), TpeOptions{}, 1);
  EXPECT_THROW(tpe.set_objectives(2), std::invalid_argument);
}

TEST(MultiObjective, TellChecksTheVector) {
  auto o = make("{kind: random}");
  const auto r = o->ask(2);
  EXPECT_THROW(o->tell(r[0].id, Outcome::success(1.0)), std::invalid_argument);
  EXPECT_THROW(o->tell(r[0].id, Outcome::of_objectives({1.0, 2.0, 3.0})), std::invalid_argument);
  o->tell(r[0].id, Outcome::of_objectives({1.0, 2.0}));
  // A constraint on a single-objective optimiser would be ignored silently: refused.
  Tpe tpe(mixed_space(), TpeOptions{}, 1);
  const auto t = tpe.ask(1);
  EXPECT_THROW(tpe.tell(t[0].id, Outcome::of_objectives({1.0}, 0.5)), std::invalid_argument);
}

TEST(MultiObjective, EveryKindIsDeterministicAndReplaysFromItsJsonLog) {
  for (const auto& yaml : kMultiKinds) {
    auto a = make(yaml);
    auto b = make(yaml);
    drive(*a, 12);
    drive(*b, 12);
    ASSERT_EQ(a->trials().size(), b->trials().size()) << yaml;
    for (std::size_t i = 0; i < a->trials().size(); ++i) {
      ASSERT_EQ(a->trials()[i].request.config, b->trials()[i].request.config) << yaml << " " << i;
    }
    // Killed with a batch outstanding: the stored log replays, the outstanding requests come
    // back with the same ids, and the study goes on with the same asks as one never killed.
    auto killed = make(yaml);
    drive(*killed, 6);
    const auto pending = killed->ask(3);
    const auto stored = nlohmann::json::parse(to_json(killed->events()).dump());
    auto resumed = make(yaml);
    resumed->replay(events_from_json(stored));
    EXPECT_EQ(resumed->outstanding(), pending.size()) << yaml;
    for (const auto& r : pending) resumed->tell(r.id, two_objectives(r.config));
    drive(*resumed, 6);
    auto straight = make(yaml);
    drive(*straight, 6);
    for (const auto& r : straight->ask(3)) straight->tell(r.id, two_objectives(r.config));
    drive(*straight, 6);
    ASSERT_EQ(resumed->trials().size(), straight->trials().size()) << yaml;
    for (std::size_t i = 0; i < straight->trials().size(); ++i) {
      EXPECT_EQ(resumed->trials()[i].request.config, straight->trials()[i].request.config)
          << yaml << " trial " << i;
    }
    // Another seed, another search (grid has none).
    if (yaml != "{kind: grid}") {
      auto other = make(yaml, 8);
      drive(*other, 6);
      EXPECT_NE(other->trials()[0].request.config, a->trials()[0].request.config) << yaml;
    }
  }
}

TEST(MultiObjective, ParetoFrontOfTheToldTrials) {
  auto o = make("{kind: random}");
  const auto r = o->ask(6);
  o->tell(r[0].id, Outcome::of_objectives({1, 3}));
  o->tell(r[1].id, Outcome::of_objectives({2, 2}));
  o->tell(r[2].id, Outcome::of_objectives({2, 2}));       // a copy: on the front too
  o->tell(r[3].id, Outcome::of_objectives({3, 3}));       // dominated
  o->tell(r[4].id, Outcome::of_objectives({0, 0}, 0.1));  // infeasible
  o->tell(r[5].id, Outcome::failure("crash"));
  std::vector<TrialId> front;
  for (const auto* t : o->pareto_front()) front.push_back(t->request.id);
  EXPECT_EQ(front, (std::vector<TrialId>{0, 1, 2}));
  EXPECT_EQ(o->incumbent(), nullptr);
  EXPECT_EQ(o->best(), nullptr);
}

TEST(MultiObjective, Nsga2SurvivorsAvoidFailuresAndInfeasibleConfigs) {
  auto o = make("{kind: nsga2, population: 20, generations: 12}");
  drive(*o, 1000);
  EXPECT_TRUE(o->finished());
  EXPECT_EQ(o->trials().size(), 20u * 12u);
  const auto& nsga2 = dynamic_cast<const Nsga2&>(*o);
  ASSERT_EQ(nsga2.survivors().size(), 20u);
  for (const auto& s : nsga2.survivors()) {
    ASSERT_TRUE(s.outcome->ok());
    EXPECT_TRUE(s.outcome->feasible());
    EXPECT_LT(std::get<std::int64_t>(s.config.at("n")), 16);
  }
  // Survivors are ranked: front 0 first, and within a front by crowding (larger first).
  for (std::size_t i = 1; i < nsga2.survivors().size(); ++i) {
    const auto& a = nsga2.survivors()[i - 1];
    const auto& b = nsga2.survivors()[i];
    EXPECT_TRUE(a.rank < b.rank || (a.rank == b.rank && a.crowding >= b.crowding)) << i;
  }
}

TEST(MultiObjective, Nsga2OrderRanksFrontsThenCrowdingThenFailures) {
  std::vector<Nsga2::Individual> pool(6);
  const std::vector<std::optional<Outcome>> outcomes = {
      Outcome::of_objectives({0, 4}), Outcome::of_objectives({1, 2}),
      Outcome::failure("lost"),       Outcome::of_objectives({2, 1}),
      Outcome::of_objectives({4, 0}), Outcome::of_objectives({3, 3})};
  for (std::size_t i = 0; i < pool.size(); ++i) {
    pool[i].trial = i;
    pool[i].outcome = outcomes[i];
  }
  // Front 0: 0 and 4 (crowding infinite, by trial), 1 and 3 (1.25 each, by trial); front 1:
  // 5; the failure last.
  EXPECT_EQ(nsga2_order(pool), (std::vector<std::size_t>{0, 4, 1, 3, 5, 2}));
  EXPECT_EQ(pool[5].rank, 1u);
  EXPECT_EQ(pool[2].rank, 2u);
  EXPECT_DOUBLE_EQ(pool[1].crowding, 1.25);
}

TEST(MultiObjective, Nsga2BeatsRandomSearchOnZdt1) {
  const auto f = zdt1(10);
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    Nsga2Options o;
    o.population = 40;
    o.generations = 40;
    Nsga2 nsga2(f.space, o, seed);
    nsga2.set_objectives(2);
    RandomSearch random(f.space, seed);
    random.set_objectives(2);
    const double hv_nsga2 =
        hypervolume_after(run_multi_objective_benchmark(nsga2, f, 1600), 1600, f);
    const double hv_random =
        hypervolume_after(run_multi_objective_benchmark(random, f, 1600), 1600, f);
    // Random search on 10 variables stays far from the front (g >> 1); NSGA-II nears it.
    EXPECT_GT(hv_nsga2, 0.55) << seed;
    EXPECT_GT(hv_nsga2, hv_random + 0.2) << seed;
  }
}

TEST(MultiObjective, MotpeGoodGroupByRankThenHypervolume) {
  TpeOptions options = motpe_default_options();
  options.n_startup = 10;
  options.gamma = 0.5;  // 10 told -> 5 good
  MoTpe motpe(mixed_space(), options, 3);
  motpe.set_objectives(2);
  const auto r = motpe.ask(10);
  const std::vector<std::optional<Outcome>> outcomes = {
      Outcome::of_objectives({1, 4}), Outcome::of_objectives({2, 2}),
      Outcome::of_objectives({4, 1}), Outcome::of_objectives({2, 5}),
      Outcome::of_objectives({3, 3}), Outcome::of_objectives({5, 2}),
      Outcome::of_objectives({4, 4}), Outcome::failure("lost"),
      Outcome::of_objectives({9, 9}), Outcome::of_objectives({1.5, 3})};
  for (std::size_t i = 0; i < r.size(); ++i) motpe.tell(r[i].id, *outcomes[i]);
  // Front 0 is {0, 1, 2, 9} (4 fit); front 1 is {3, 4, 5}, cut to one by hypervolume against
  // (5.5, 5.5): (3, 3) adds 6.25, the others 1.75 each.
  EXPECT_EQ(motpe.good_group(), (std::vector<TrialId>{0, 1, 2, 4, 9}));

  // Trial 9 infeasible instead: front 0 is {0, 1, 2}, two of front 1 are needed: (3, 3) first,
  // then (2, 5) and (5, 2) tie at 0.5 and the earlier trial wins.
  MoTpe constrained(mixed_space(), options, 3);
  constrained.set_objectives(2);
  const auto c = constrained.ask(10);
  for (std::size_t i = 0; i < c.size(); ++i) {
    constrained.tell(c[i].id, i == 9 ? Outcome::of_objectives({1.5, 3}, 0.1) : *outcomes[i]);
  }
  EXPECT_EQ(constrained.good_group(), (std::vector<TrialId>{0, 1, 2, 3, 4}));
}

TEST(MultiObjective, MotpeBeatsRandomSearchOnZdt1) {
  const auto f = zdt1(5);
  int wins = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    MoTpe motpe(f.space, motpe_default_options(), seed);
    motpe.set_objectives(2);
    RandomSearch random(f.space, seed);
    random.set_objectives(2);
    const double hv_motpe = hypervolume_after(run_multi_objective_benchmark(motpe, f, 200), 200, f);
    const double hv_random =
        hypervolume_after(run_multi_objective_benchmark(random, f, 200), 200, f);
    wins += hv_motpe > hv_random + 0.05 ? 1 : 0;
  }
  // bench/optim_pareto: median 0.35 against 0.001 at 200 evaluations over 10 seeds.
  EXPECT_GE(wins, 5);
}

TEST(MultiObjective, TestProblemsHaveTheirFronts) {
  // Pareto-optimal configs (x2.. = 0 for ZDT, 1/2 for DTLZ2) lie on the stated front, and a
  // dense sample of it has (just under) the stated hypervolume.
  for (const auto& f : {zdt1(5), zdt2(5), dtlz2(5)}) {
    const bool dtlz = f.name.starts_with("DTLZ2");
    std::vector<std::vector<double>> front;
    for (int i = 0; i <= 4000; ++i) {
      Config c;
      for (const auto& p : f.space.parameters()) c[p.name()] = ParamValue{dtlz ? 0.5 : 0.0};
      c["x01"] = ParamValue{i / 4000.0};
      const auto v = f.evaluate(c);
      const double x = i / 4000.0;
      if (f.name.starts_with("ZDT1")) {
        EXPECT_NEAR(v[1], 1.0 - std::sqrt(x), 1e-12);
      } else if (f.name.starts_with("ZDT2")) {
        EXPECT_NEAR(v[1], 1.0 - x * x, 1e-12);
      } else {
        EXPECT_NEAR(v[0] * v[0] + v[1] * v[1], 1.0, 1e-12);
      }
      front.push_back(v);
    }
    const double hv = hypervolume(front, f.reference);
    EXPECT_LE(hv, f.front_hypervolume + 1e-12) << f.name;
    EXPECT_GT(hv, f.front_hypervolume - 1e-3) << f.name;
  }
  EXPECT_NEAR(zdt1().front_hypervolume, 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(dtlz2().front_hypervolume, 0.214601836602552, 1e-12);
}

}  // namespace
}  // namespace slamtune::optim
