#include "traj/association.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <tuple>

#include "core/input_error.hpp"

namespace slamtune::traj {
namespace {

// evo's matching_time_indices: for each query stamp the nearest of `stamps + shift` (first one
// on a tie, as numpy's argmin), kept when |difference| <= max_diff. `stamps` are increasing, so
// a binary search replaces evo's full scan with the same result.
void nearest_matches(const std::vector<double>& queries, const std::vector<double>& stamps,
                     double shift, double max_diff, std::vector<std::size_t>& query_ids,
                     std::vector<std::size_t>& match_ids) {
  const std::size_t n = stamps.size();
  auto shifted = [&](std::size_t k) { return stamps[k] + shift; };
  std::size_t hint = 0;  // queries are increasing too: search forward from the last position
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const double q = queries[i];
    if (i > 0 && q < queries[i - 1]) hint = 0;  // unsorted input: search from the start
    // First k with shifted(k) >= q, searching from the previous answer: gallop forward (the
    // answer is usually a step or two on), then bisect the last stride.
    std::size_t lo = hint, stride = 1;
    while (lo + stride < n && shifted(lo + stride) < q) {
      lo += stride;
      stride *= 2;
    }
    std::size_t hi = std::min(n, lo + stride);
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (shifted(mid) < q)
        lo = mid + 1;
      else
        hi = mid;
    }
    hint = lo > 0 ? lo - 1 : 0;
    std::size_t best = n;
    double best_diff = 0.0;
    if (lo > 0) {
      best = lo - 1;
      best_diff = std::abs(shifted(lo - 1) - q);
    }
    if (lo < n) {
      const double diff = std::abs(shifted(lo) - q);
      if (best == n || diff < best_diff) {
        best = lo;
        best_diff = diff;
      }
    }
    // Equal stamps (kept, as evo keeps them): argmin names the first of them. `lo` already is
    // the first of its stamp; a match below it may be the last of several.
    while (best != n && best > 0 && best < lo && stamps[best - 1] == stamps[best]) --best;
    if (best != n && best_diff <= max_diff) {
      query_ids.push_back(i);
      match_ids.push_back(best);
    }
  }
}

Association associate_evo(const Trajectory& ref, const Trajectory& est, double max_diff,
                          double offset) {
  Association a;
  // evo queries with the shorter trajectory; on equal length the estimate queries.
  const bool est_longer = est.size() > ref.size();
  if (est_longer) {
    nearest_matches(ref.stamps, est.stamps, offset, max_diff, a.ref, a.est);
  } else {
    nearest_matches(est.stamps, ref.stamps, -offset, max_diff, a.est, a.ref);
  }
  a.count = a.ref.size();
  return a;
}

Association associate_tum(const Trajectory& ref, const Trajectory& est, double max_diff,
                          double offset) {
  // Candidates (difference, ref stamp, est stamp) as associate.py sorts them; a sliding window
  // over the sorted est stamps replaces its all-pairs scan.
  struct Candidate {
    double diff;
    std::size_t r;
    std::size_t e;
  };
  // associate.py reads each file into a dict keyed by stamp, so of several poses with one
  // stamp only the last exists for it: the others never become candidates.
  const auto shadowed = [](const std::vector<double>& stamps, std::size_t k) {
    return k + 1 < stamps.size() && stamps[k + 1] == stamps[k];
  };
  std::vector<Candidate> candidates;
  std::size_t first = 0;
  for (std::size_t r = 0; r < ref.size(); ++r) {
    if (shadowed(ref.stamps, r)) continue;
    const double a = ref.stamps[r];
    while (first < est.size() && est.stamps[first] + offset <= a - max_diff) ++first;
    for (std::size_t e = first; e < est.size(); ++e) {
      const double b = est.stamps[e] + offset;
      if (b >= a + max_diff) break;
      if (shadowed(est.stamps, e)) continue;
      const double diff = std::abs(a - b);
      if (diff < max_diff) candidates.push_back({diff, r, e});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return std::tie(x.diff, x.r, x.e) < std::tie(y.diff, y.r, y.e);
  });
  std::vector<bool> ref_used(ref.size(), false), est_used(est.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  for (const Candidate& c : candidates) {
    if (ref_used[c.r] || est_used[c.e]) continue;
    ref_used[c.r] = est_used[c.e] = true;
    matches.emplace_back(c.r, c.e);
  }
  std::sort(matches.begin(), matches.end());
  Association a;
  a.count = matches.size();
  a.ref.reserve(matches.size());
  a.est.reserve(matches.size());
  for (const auto& [r, e] : matches) {
    a.ref.push_back(r);
    a.est.push_back(e);
  }
  return a;
}

}  // namespace

AssociationMethod parse_association_method(std::string_view text, const std::string& option) {
  std::string name(text);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (name == "evo") return AssociationMethod::evo;
  if (name == "tum") return AssociationMethod::tum;
  throw InputError(option, 0, fmt::format("unknown association '{}'; use evo or tum", text));
}

double default_max_diff(AssociationMethod method) {
  return method == AssociationMethod::tum ? 0.02 : 0.01;
}

Association associate(const Trajectory& ref, const Trajectory& est,
                      const AssociationOptions& options) {
  if (ref.empty() || est.empty()) {
    throw InputError("association", 0, "a trajectory has no poses; nothing to compare");
  }
  const bool by_time = ref.has_stamps() && est.has_stamps() && !options.force_index;
  if (!by_time) {
    if (ref.size() != est.size()) {
      throw InputError(
          "association", 0,
          fmt::format("the reference has {} poses and the estimate {}; without timestamps on "
                      "both sides poses are matched by index, so the counts must be equal "
                      "(give --ref-times/--est-times or use a stamped format)",
                      ref.size(), est.size()));
    }
    Association a;
    a.by_index = true;
    a.count = ref.size();
    return a;
  }
  const double max_diff =
      options.max_diff >= 0.0 ? options.max_diff : default_max_diff(options.method);
  Association a = options.method == AssociationMethod::tum
                      ? associate_tum(ref, est, max_diff, options.offset)
                      : associate_evo(ref, est, max_diff, options.offset);
  if (a.count == 0) {
    throw InputError(
        "association", 0,
        fmt::format("no timestamps match between reference ({:.6f}..{:.6f} s) and estimate "
                    "({:.6f}..{:.6f} s) with max difference {} s and offset {} s; check the "
                    "stamps' units or raise --max-diff / set --offset",
                    ref.stamps.front(), ref.stamps.back(), est.stamps.front(), est.stamps.back(),
                    max_diff, options.offset));
  }
  return a;
}

Trajectory associated_reference(const Trajectory& ref, const Association& association) {
  if (association.by_index) return ref;
  return ref.select(association.ref);
}

Trajectory associated_estimate(const Trajectory& est, const Association& association) {
  if (association.by_index) return est;
  return est.select(association.est);
}

}  // namespace slamtune::traj
