// Grid and random search: coverage, order, exhaustion, no repeats.
#include <gtest/gtest.h>

#include <set>

#include "optim/grid_search.hpp"
#include "optim/random_search.hpp"

namespace slamtune::optim {
namespace {

SearchSpace small_space() {
  return SearchSpace({Parameter::thesis("fast", ParamType::kInt, ParamValue{std::int64_t{4}}),
                      Parameter::values("obs", ParamType::kInt,
                                        {ParamValue{std::int64_t{1}}, ParamValue{std::int64_t{2}},
                                         ParamValue{std::int64_t{3}}}),
                      Parameter::categorical("mode", {"a", "b"})});
}

TEST(GridSearch, CoversExactlyTheProductInStableOrder) {
  const auto space = small_space();
  // thesis rule for 4: 2 + 0.3 i rounded -> 2..8 (7 values); 7 * 3 * 2 = 42 points.
  ASSERT_EQ(space.find("fast")->values().size(), 7u);
  GridSearch grid(space);
  EXPECT_EQ(grid.grid_size(), 42u);
  std::set<std::string> seen;
  std::vector<std::string> order;
  while (!grid.finished()) {
    const auto batch = grid.ask(5);
    ASSERT_FALSE(batch.empty());
    for (const auto& r : batch) {
      EXPECT_TRUE(space.contains(r.config));
      EXPECT_TRUE(seen.insert(config_key(r.config)).second) << "repeated grid point";
      order.push_back(config_key(r.config));
      grid.tell(r.id, Outcome::success(1.0));
    }
  }
  EXPECT_EQ(seen.size(), 42u);
  // Every combination of the value lists is there.
  for (const auto& f : space.find("fast")->values()) {
    for (const auto& o : space.find("obs")->values()) {
      for (const auto& m : space.find("mode")->values()) {
        const Config c{{"fast", f}, {"obs", o}, {"mode", m}};
        EXPECT_TRUE(seen.contains(config_key(c))) << config_key(c);
      }
    }
  }
  // First parameter slowest, last fastest.
  EXPECT_EQ(order[0], "fast=2,mode=a,obs=1");
  EXPECT_EQ(order[1], "fast=2,mode=b,obs=1");
  EXPECT_EQ(order[2], "fast=2,mode=a,obs=2");
  EXPECT_TRUE(grid.ask(3).empty());
  // Stable: a second grid asks the same sequence.
  GridSearch again(space);
  const auto first = again.ask(42);
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(config_key(first[i].config), order[i]);
}

TEST(RandomSearch, NoRepeatUntilExhaustedThenFinished) {
  const auto space = small_space();
  RandomSearch random(space, 5);
  std::set<std::string> seen;
  for (int round = 0; round < 100 && !random.finished(); ++round) {
    for (const auto& r : random.ask(4)) {
      EXPECT_TRUE(space.contains(r.config));
      EXPECT_TRUE(seen.insert(config_key(r.config)).second) << "repeat before exhaustion";
      random.tell(r.id, Outcome::success(0.0));
    }
  }
  EXPECT_TRUE(random.finished());
  EXPECT_EQ(seen.size(), 42u);
  EXPECT_TRUE(random.ask(1).empty());
}

TEST(RandomSearch, DeterministicForASeedAndUniform) {
  const SearchSpace space({Parameter::range("x", ParamType::kFloat, 0, 1),
                           Parameter::range("n", ParamType::kInt, 1, 4)});
  RandomSearch a(space, 9);
  RandomSearch b(space, 9);
  RandomSearch c(space, 10);
  const auto ra = a.ask(400);
  const auto rb = b.ask(400);
  const auto rc = c.ask(1);
  ASSERT_EQ(ra.size(), 400u);
  for (std::size_t i = 0; i < ra.size(); ++i) EXPECT_EQ(ra[i].config, rb[i].config);
  EXPECT_NE(ra[0].config, rc[0].config);
  std::array<int, 4> counts{};
  for (const auto& r : ra)
    ++counts[static_cast<std::size_t>(std::get<std::int64_t>(r.config.at("n")) - 1)];
  for (const int k : counts) EXPECT_NEAR(k, 100, 35);  // 4 sd of a binomial(400, 1/4)
  EXPECT_FALSE(a.finished());
}

}  // namespace
}  // namespace slamtune::optim
