// Non-dominated sorting, crowding distance and hypervolume against fronts worked out by hand
// (ties, duplicates and constraints included) and against brute-force definitions on random
// sets with many ties.
#include "optim/pareto.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/random.hpp"
#include "core/random_draw.hpp"

namespace slamtune::optim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<Evaluation> feasible(const std::vector<std::vector<double>>& values) {
  std::vector<Evaluation> points;
  for (const auto& v : values) points.push_back({v, 0.0});
  return points;
}

using Fronts = std::vector<std::vector<std::size_t>>;

TEST(Pareto, Dominance) {
  EXPECT_TRUE(dominates(std::vector{1.0, 2.0}, std::vector{2.0, 2.0}));
  EXPECT_FALSE(dominates(std::vector{2.0, 2.0}, std::vector{1.0, 2.0}));
  EXPECT_FALSE(dominates(std::vector{1.0, 2.0}, std::vector{1.0, 2.0}));  // equal: neither
  EXPECT_FALSE(dominates(std::vector{1.0, 3.0}, std::vector{2.0, 1.0}));
  // Constraint domination: feasibility first, then the smaller violation.
  EXPECT_TRUE(constrained_dominates({{9.0, 9.0}, 0.0}, {{0.0, 0.0}, 0.1}));
  EXPECT_TRUE(constrained_dominates({{9.0, 9.0}, 0.1}, {{0.0, 0.0}, 0.2}));
  EXPECT_FALSE(constrained_dominates({{0.0, 0.0}, 0.2}, {{9.0, 9.0}, 0.2}));
}

TEST(Pareto, TwoObjectiveFrontsWithTiesAndDuplicates) {
  const auto points = feasible({
      {1, 5},    // 0
      {2, 3},    // 1
      {2, 3},    // 2: a copy of 1, same front
      {3, 1},    // 3
      {2, 4},    // 4: same f1 as 1, worse f2 -> dominated by 1
      {4, 1},    // 5: same f2 as 3, worse f1 -> dominated by 3
      {1, 5},    // 6: a copy of 0
      {3, 3},    // 7: dominated by 1, not by 4 or 5
      {5, 5},    // 8: dominated by 7
      {0.5, 6},  // 9: the least f1
  });
  EXPECT_EQ(non_dominated_fronts(points), (Fronts{{0, 1, 2, 3, 6, 9}, {4, 5, 7}, {8}}));
  EXPECT_EQ(non_domination_ranks(points), (std::vector<std::size_t>{0, 0, 0, 0, 1, 1, 0, 1, 2, 0}));
}

TEST(Pareto, ThreeObjectiveFronts) {
  const auto points = feasible({
      {1, 2, 3},  // 0
      {3, 2, 1},  // 1
      {2, 2, 2},  // 2
      {2, 3, 3},  // 3: dominated by 2 (and 0)
      {1, 2, 3},  // 4: copy of 0
      {3, 3, 3},  // 5: dominated by 2 and 3 -> behind 3
  });
  EXPECT_EQ(non_dominated_fronts(points), (Fronts{{0, 1, 2, 4}, {3}, {5}}));
}

TEST(Pareto, ConstraintDominationOrdersInfeasiblePointsByViolation) {
  const std::vector<Evaluation> points = {
      {{5, 5}, 0.0},  // 0
      {{0, 0}, 1.0},  // 1: the best values, the largest violation
      {{6, 4}, 0.0},  // 2
      {{9, 9}, 0.5},  // 3: same violation as 4: one front whatever the values
      {{1, 1}, 0.5},  // 4
      {{6, 6}, 0.0},  // 5: dominated by 0
  };
  EXPECT_EQ(non_dominated_fronts(points), (Fronts{{0, 2}, {5}, {3, 4}, {1}}));
}

// Brute force: peel off the points no remaining point dominates.
Fronts peel(const std::vector<Evaluation>& points) {
  Fronts fronts;
  std::vector<bool> done(points.size(), false);
  std::size_t left = points.size();
  while (left > 0) {
    std::vector<std::size_t> front;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (done[i]) continue;
      bool dominated = false;
      for (std::size_t j = 0; j < points.size() && !dominated; ++j) {
        dominated = !done[j] && constrained_dominates(points[j], points[i]);
      }
      if (!dominated) front.push_back(i);
    }
    for (const std::size_t i : front) done[i] = true;
    left -= front.size();
    fronts.push_back(front);
  }
  return fronts;
}

TEST(Pareto, SortMatchesTheDefinitionOnRandomSetsWithTies) {
  Rng rng(3);
  for (const std::size_t m : {std::size_t{2}, std::size_t{3}, std::size_t{4}}) {
    for (int set = 0; set < 40; ++set) {
      std::vector<Evaluation> points;
      const std::size_t n = 1 + draw_index(rng, 60);
      for (std::size_t i = 0; i < n; ++i) {
        Evaluation e;
        // Values from a handful of levels, so ties and copies are common.
        for (std::size_t k = 0; k < m; ++k)
          e.values.push_back(static_cast<double>(draw_index(rng, 5)));
        if (draw_unit(rng) < 0.2) e.violation = static_cast<double>(1 + draw_index(rng, 3)) / 4.0;
        points.push_back(e);
      }
      ASSERT_EQ(non_dominated_fronts(points), peel(points)) << m << " objectives, set " << set;
    }
  }
}

TEST(Pareto, CrowdingDistanceByHand) {
  const auto spread = feasible({{0, 4}, {1, 2}, {2, 1}, {4, 0}});
  const std::vector<std::size_t> all = {0, 1, 2, 3};
  // f1: 1 gets (2 - 0) / 4, 2 gets (4 - 1) / 4; f2: 1 gets (4 - 1) / 4, 2 gets (2 - 0) / 4.
  EXPECT_EQ(crowding_distances(spread, all), (std::vector<double>{kInf, 1.25, 1.25, kInf}));

  // A copy: f1 ties ordered by index (1 before 2): 1 gets (1 - 0) / 4, 2 gets (4 - 1) / 4;
  // f2 ties ordered likewise (1 before 2): 1 gets (2 - 0) / 4, 2 gets (4 - 2) / 4.
  const auto copies = feasible({{0, 4}, {1, 2}, {1, 2}, {4, 0}});
  EXPECT_EQ(crowding_distances(copies, all), (std::vector<double>{kInf, 0.75, 1.25, kInf}));

  // Copies of an extreme: 0 is first in f1 and 1 last in f2, so both are boundaries; 2 has
  // neighbours 1 and 3 in f1, (4 - 0) / 4, and 3 and 0 in f2, (4 - 0) / 4.
  const auto extremes = feasible({{0, 4}, {0, 4}, {2, 1}, {4, 0}});
  EXPECT_EQ(crowding_distances(extremes, all), (std::vector<double>{kInf, kInf, 2.0, kInf}));

  // An objective without range adds nothing but still marks its ends.
  const auto flat = feasible({{1, 0, 2}, {1, 1, 1}, {1, 2, 0}});
  EXPECT_EQ(crowding_distances(flat, std::vector<std::size_t>{0, 1, 2}),
            (std::vector<double>{kInf, 2.0, kInf}));

  // Two members: both boundaries. A subset of the points: only those members count.
  EXPECT_EQ(crowding_distances(spread, std::vector<std::size_t>{1, 2}),
            (std::vector<double>{kInf, kInf}));
}

TEST(Pareto, HypervolumeByHand) {
  const std::vector<std::vector<double>> staircase = {{1, 3}, {2, 2}, {3, 1}};
  EXPECT_DOUBLE_EQ(hypervolume(staircase, std::vector{4.0, 4.0}), 3.0 + 2.0 + 1.0);
  // A dominated point, a copy, one beyond the reference and one on its edge add nothing.
  auto padded = staircase;
  padded.insert(padded.end(), {{3, 3}, {2, 2}, {5, 0}, {0, 4}});
  EXPECT_DOUBLE_EQ(hypervolume(padded, std::vector{4.0, 4.0}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume(std::vector<std::vector<double>>{}, std::vector{4.0, 4.0}), 0.0);
  // One objective: the longest segment.
  EXPECT_DOUBLE_EQ(hypervolume(std::vector<std::vector<double>>{{3}, {1}, {2}}, std::vector{5.0}),
                   4.0);
  // Three: one box; two overlapping boxes 4 + 2 - 1.
  EXPECT_DOUBLE_EQ(
      hypervolume(std::vector<std::vector<double>>{{1, 1, 1}}, std::vector{2.0, 3.0, 4.0}), 6.0);
  EXPECT_DOUBLE_EQ(hypervolume(std::vector<std::vector<double>>{{0, 0, 1}, {1, 1, 0}},
                               std::vector{2.0, 2.0, 2.0}),
                   5.0);
  EXPECT_THROW(hypervolume(staircase, std::vector{4.0, 4.0, 4.0}), std::invalid_argument);
}

// Inclusion-exclusion over every subset: the union of boxes, exactly, for a few points.
double union_of_boxes(const std::vector<std::vector<double>>& points,
                      const std::vector<double>& reference) {
  double volume = 0.0;
  const std::size_t n = points.size();
  for (std::size_t mask = 1; mask < (std::size_t{1} << n); ++mask) {
    double box = 1.0;
    for (std::size_t k = 0; k < reference.size(); ++k) {
      double corner = -kInf;
      for (std::size_t i = 0; i < n; ++i) {
        if (mask & (std::size_t{1} << i)) corner = std::max(corner, points[i][k]);
      }
      box *= std::max(0.0, reference[k] - corner);
    }
    volume += (__builtin_popcountll(mask) % 2 == 1 ? box : -box);
  }
  return volume;
}

TEST(Pareto, HypervolumeMatchesInclusionExclusion) {
  Rng rng(5);
  for (const std::size_t m : {std::size_t{2}, std::size_t{3}, std::size_t{4}}) {
    for (int set = 0; set < 30; ++set) {
      std::vector<std::vector<double>> points;
      const std::size_t n = 1 + draw_index(rng, 8);
      for (std::size_t i = 0; i < n; ++i) {
        std::vector<double> p;
        for (std::size_t k = 0; k < m; ++k)
          p.push_back(static_cast<double>(draw_index(rng, 6)) / 4.0);
        points.push_back(p);
      }
      const std::vector<double> reference(m, 1.0);
      ASSERT_NEAR(hypervolume(points, reference), union_of_boxes(points, reference), 1e-12)
          << m << " objectives, set " << set;
    }
  }
}

TEST(Pareto, GreedyHypervolumeSubsetByHand) {
  const std::vector<std::vector<double>> front = {{0, 4}, {1, 2}, {2, 1}, {4, 0}};
  // Alone against (5, 5): 5, 12, 12, 5 -> 1 (the lower index of the tie); then 2 adds 3, 0
  // adds 1, 3 adds 2.
  EXPECT_EQ(greedy_hypervolume_subset(front, std::vector<std::size_t>{0, 1, 2, 3}, 2,
                                      std::vector{5.0, 5.0}),
            (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(
      greedy_hypervolume_subset(front, std::vector<std::size_t>{3, 0}, 5, std::vector{5.0, 5.0}),
      (std::vector<std::size_t>{0, 3}));
}

}  // namespace
}  // namespace slamtune::optim
