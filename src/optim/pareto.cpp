#include "optim/pareto.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace slamtune::optim {

bool dominates(std::span<const double> a, std::span<const double> b) {
  bool better = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] > b[k]) return false;
    if (a[k] < b[k]) better = true;
  }
  return better;
}

bool constrained_dominates(const Evaluation& a, const Evaluation& b) {
  const bool a_feasible = a.violation == 0.0;
  const bool b_feasible = b.violation == 0.0;
  if (a_feasible != b_feasible) return a_feasible;
  if (!a_feasible) return a.violation < b.violation;
  return dominates(a.values, b.values);
}

namespace {

// Fronts of feasible points, as indices into `points`, members in lexicographic order.
std::vector<std::vector<std::size_t>> sort_feasible(std::span<const Evaluation> points,
                                                    std::vector<std::size_t> order) {
  // Lexicographic order: a point can only be dominated by one before it (a dominator is no
  // larger anywhere and smaller somewhere, so it comes first); equal points keep index order.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return points[a].values < points[b].values;
  });
  std::vector<std::vector<std::size_t>> fronts;
  const std::size_t m = order.empty() ? 0 : points[order.front()].values.size();
  const auto dominated_by_front = [&](std::size_t front, std::size_t p) {
    const auto& members = fronts[front];
    if (m == 2) {
      // Members come in increasing f1, so (being mutually non-dominated) in decreasing f2, and
      // p's f1 is >= theirs: only the last member, with the least f2, can dominate p.
      const auto& last = points[members.back()].values;
      const auto& v = points[p].values;
      return last[1] < v[1] || (last[1] == v[1] && last[0] < v[0]);
    }
    // The latest members are the likeliest dominators (closest in the order).
    for (auto it = members.rbegin(); it != members.rend(); ++it) {
      if (dominates(points[*it].values, points[p].values)) return true;
    }
    return false;
  };
  for (const std::size_t p : order) {
    // Being dominated by front k + 1 implies being dominated by front k (its dominator is
    // dominated there), so the fronts p is dominated by are a prefix: binary search for two
    // objectives, where one test is O(1); a scan otherwise.
    std::size_t lo = 0;
    std::size_t hi = fronts.size();
    if (m == 2) {
      while (lo < hi) {
        const std::size_t mid = lo + (hi - lo) / 2;
        if (dominated_by_front(mid, p)) {
          lo = mid + 1;
        } else {
          hi = mid;
        }
      }
    } else {
      while (lo < fronts.size() && dominated_by_front(lo, p)) ++lo;
    }
    if (lo == fronts.size()) fronts.emplace_back();
    fronts[lo].push_back(p);
  }
  return fronts;
}

}  // namespace

std::vector<std::vector<std::size_t>> non_dominated_fronts(std::span<const Evaluation> points) {
  std::vector<std::size_t> feasible;
  std::vector<std::size_t> infeasible;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].values.size() != points.front().values.size()) {
      throw std::invalid_argument("non-dominated sort: points of different lengths");
    }
    (points[i].violation == 0.0 ? feasible : infeasible).push_back(i);
  }
  auto fronts = sort_feasible(points, std::move(feasible));
  std::stable_sort(infeasible.begin(), infeasible.end(), [&](std::size_t a, std::size_t b) {
    return points[a].violation < points[b].violation;
  });
  for (std::size_t i = 0; i < infeasible.size(); ++i) {
    if (i == 0 || points[infeasible[i]].violation != points[infeasible[i - 1]].violation) {
      fronts.emplace_back();
    }
    fronts.back().push_back(infeasible[i]);
  }
  for (auto& front : fronts) std::sort(front.begin(), front.end());
  return fronts;
}

std::vector<std::size_t> non_domination_ranks(std::span<const Evaluation> points) {
  std::vector<std::size_t> ranks(points.size(), 0);
  const auto fronts = non_dominated_fronts(points);
  for (std::size_t f = 0; f < fronts.size(); ++f) {
    for (const std::size_t i : fronts[f]) ranks[i] = f;
  }
  return ranks;
}

std::vector<double> crowding_distances(std::span<const Evaluation> points,
                                       std::span<const std::size_t> front) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  std::vector<double> distance(front.size(), 0.0);
  if (front.size() <= 2) {
    std::fill(distance.begin(), distance.end(), kInfinity);
    return distance;
  }
  const std::size_t m = points[front.front()].values.size();
  std::vector<std::size_t> order(front.size());  // positions in `front`
  for (std::size_t k = 0; k < m; ++k) {
    std::iota(order.begin(), order.end(), std::size_t{0});
    const auto value = [&](std::size_t position) { return points[front[position]].values[k]; };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (value(a) != value(b)) return value(a) < value(b);
      return front[a] < front[b];
    });
    distance[order.front()] = kInfinity;
    distance[order.back()] = kInfinity;
    const double range = value(order.back()) - value(order.front());
    if (range <= 0.0) continue;
    for (std::size_t i = 1; i + 1 < order.size(); ++i) {
      distance[order[i]] += (value(order[i + 1]) - value(order[i - 1])) / range;
    }
  }
  return distance;
}

namespace {

// The hypervolume of points (each of the first `m` coordinates strictly below the reference's).
double hypervolume_of(std::vector<const double*> points, std::span<const double> reference,
                      std::size_t m) {
  if (points.empty()) return 0.0;
  if (m == 1) {
    double least = reference[0];
    for (const double* p : points) least = std::min(least, p[0]);
    return reference[0] - least;
  }
  if (m == 2) {
    std::sort(points.begin(), points.end(), [](const double* a, const double* b) {
      return a[0] != b[0] ? a[0] < b[0] : a[1] < b[1];
    });
    double volume = 0.0;
    double ceiling = reference[1];  // the least f2 so far
    for (const double* p : points) {
      if (p[1] < ceiling) {
        volume += (reference[0] - p[0]) * (ceiling - p[1]);
        ceiling = p[1];
      }
    }
    return volume;
  }
  // Slices along the last objective: between consecutive values of it, the points at or below
  // the slice's floor give an (m-1)-dimensional hypervolume, times the slice's depth.
  const std::size_t last = m - 1;
  std::sort(points.begin(), points.end(),
            [last](const double* a, const double* b) { return a[last] < b[last]; });
  double volume = 0.0;
  std::vector<const double*> below;
  for (std::size_t i = 0; i < points.size(); ++i) {
    below.push_back(points[i]);
    const double top = i + 1 < points.size() ? points[i + 1][last] : reference[last];
    const double depth = top - points[i][last];
    if (depth > 0.0) volume += depth * hypervolume_of(below, reference, last);
  }
  return volume;
}

}  // namespace

double hypervolume(std::span<const std::vector<double>> points, std::span<const double> reference) {
  std::vector<const double*> inside;
  for (const auto& p : points) {
    if (p.size() != reference.size()) {
      throw std::invalid_argument("hypervolume: a point of " + std::to_string(p.size()) +
                                  " objectives against a reference of " +
                                  std::to_string(reference.size()));
    }
    bool below = true;
    for (std::size_t k = 0; k < p.size(); ++k) below = below && p[k] < reference[k];
    if (below) inside.push_back(p.data());
  }
  if (reference.empty()) return 0.0;
  return hypervolume_of(std::move(inside), reference, reference.size());
}

std::vector<std::size_t> greedy_hypervolume_subset(std::span<const std::vector<double>> points,
                                                   std::span<const std::size_t> candidates,
                                                   std::size_t k,
                                                   std::span<const double> reference) {
  std::vector<std::size_t> chosen;
  std::vector<std::size_t> left(candidates.begin(), candidates.end());
  std::sort(left.begin(), left.end());
  std::vector<std::vector<double>> taken;
  double volume = 0.0;
  while (chosen.size() < k && !left.empty()) {
    std::size_t best = 0;
    double best_gain = -1.0;
    double best_volume = volume;
    for (std::size_t c = 0; c < left.size(); ++c) {
      taken.push_back(points[left[c]]);
      const double with = hypervolume(taken, reference);
      taken.pop_back();
      if (with - volume > best_gain) {
        best_gain = with - volume;
        best_volume = with;
        best = c;
      }
    }
    chosen.push_back(left[best]);
    taken.push_back(points[left[best]]);
    volume = best_volume;
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return chosen;
}

}  // namespace slamtune::optim
