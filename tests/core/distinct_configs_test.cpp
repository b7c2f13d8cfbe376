// Each distinct config once, at its best objective, in the order first met: what selection
// keeps of a train step.
#include "core/distinct_configs.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "core/config_identity.hpp"

namespace slamtune {
namespace {

TEST(DistinctConfigs, EachConfigOnceAtItsFirstLowestObjectiveInTheOrderFirstMet) {
  const Config a{{"x", 0.5}}, b{{"x", 0.25}}, c{{"x", std::int64_t{1}}}, d{{"x", 1.0}};
  const Config a_again = a, b_again = b;
  //                                        0    1    2         3    4         5    6
  const std::vector<const Config*> configs{&b, &a, &a_again, &c, &b_again, &d, &a};
  const std::vector<double> objectives{3.0, 2.0, 1.0, 5.0, 3.0, 4.0, 1.0};
  const auto distinct = best_of_each_config(configs, objectives);
  ASSERT_EQ(distinct.size(), 4u);  // c (an integer 1) and d (a double 1.0) differ
  EXPECT_EQ(distinct[0].first, 0u);
  EXPECT_EQ(distinct[0].best, 0u);  // b's tie at 4 does not replace its first 3.0
  EXPECT_EQ(distinct[1].first, 1u);
  EXPECT_EQ(distinct[1].best, 2u);  // the first of a's two 1.0s
  EXPECT_EQ(distinct[2].first, 3u);
  EXPECT_EQ(distinct[2].best, 3u);
  EXPECT_EQ(distinct[3].first, 5u);
  EXPECT_EQ(distinct[3].best, 5u);
  EXPECT_TRUE(best_of_each_config({}, {}).empty());
  EXPECT_THROW(best_of_each_config(configs, std::vector<double>{1.0}), std::invalid_argument);
}

// Against the plain definition (a scan of every earlier entry), on random lists with many
// repeats and configs that differ only in a value's type or a parameter's name.
TEST(DistinctConfigs, AgreesWithAScanOfEveryEarlierEntry) {
  std::mt19937 random(7);
  for (int round = 0; round < 20; ++round) {
    std::vector<Config> storage;
    std::uniform_int_distribution<int> value(0, 6), kind(0, 2);
    std::uniform_int_distribution<int> score(0, 4);
    for (int i = 0; i < 60; ++i) {
      Config config;
      const int v = value(random);
      switch (kind(random)) {
        case 0:
          config["p"] = std::int64_t{v};
          break;
        case 1:
          config["p"] = static_cast<double>(v);
          break;
        default:
          config["q"] = std::to_string(v);
      }
      storage.push_back(config);
    }
    std::vector<const Config*> configs;
    std::vector<double> objectives;
    for (const auto& config : storage) {
      configs.push_back(&config);
      objectives.push_back(score(random));
    }
    const ConfigIdentityEqual equal;
    std::vector<DistinctConfig> expected;
    for (std::size_t i = 0; i < configs.size(); ++i) {
      bool seen = false;
      for (auto& e : expected) {
        if (!equal(configs[e.first], configs[i])) continue;
        seen = true;
        if (objectives[i] < objectives[e.best]) e.best = i;
      }
      if (!seen) expected.push_back({i, i});
    }
    const auto distinct = best_of_each_config(configs, objectives);
    ASSERT_EQ(distinct.size(), expected.size()) << round;
    for (std::size_t k = 0; k < expected.size(); ++k) {
      EXPECT_EQ(distinct[k].first, expected[k].first) << round << " " << k;
      EXPECT_EQ(distinct[k].best, expected[k].best) << round << " " << k;
    }
  }
}

}  // namespace
}  // namespace slamtune
