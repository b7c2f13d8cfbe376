#pragma once
// Scoring a candidate config against the default on test sequences (thesis 4.1.2, methodology
// section 8). The same code scores runs of a study and numbers typed in from elsewhere (the
// thesis's own tables, another tool's runs), so the thesis's Gen1/Gen2/Gen3 rates are a test.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace slamtune::method {

// The default config's reference interval on one sequence: [l_d, u_d] around the mean x_d.
struct DefaultInterval {
  std::string sequence;
  double mean = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  std::size_t runs = 0;      // successful runs behind the interval (0 when typed in)
  std::size_t failures = 0;  // failed runs, excluded from the statistics
};

// What a candidate scored on one sequence: one run's ATE, a mean with its own CI over several
// runs, or a failure (no ATE at all; never confused with a perfect score of 0).
struct Measurement {
  enum class Kind { single_run, interval, failed };
  Kind kind = Kind::failed;
  double value = 0.0;  // the ATE of the single run, or the mean
  double lower = 0.0;  // == value for a single run
  double upper = 0.0;

  static Measurement single(double ate) { return {Kind::single_run, ate, ate, ate}; }
  static Measurement with_interval(double mean, double lower, double upper) {
    return {Kind::interval, mean, lower, upper};
  }
  static Measurement failure() { return {}; }
  bool failed() const { return kind == Kind::failed; }
};

enum class Verdict { optimal, proximal, under_performing, failed };
std::string to_string(Verdict verdict);

// optimal: hi < l_d (one run: ate < l_d); under-performing: lo > u_d (one run: ate > u_d);
// proximal otherwise; a failed run is its own verdict.
Verdict classify(const Measurement& candidate, const DefaultInterval& reference);

// Percentages of all test sequences. optimal + proximal + under_performing + failure = 100.
struct Rates {
  double optimal = 0.0;           // Do
  double proximal = 0.0;          // Dp
  double under_performing = 0.0;  // Du
  double success = 0.0;           // Ds = Do + Dp
  double failure = 0.0;           // Df (rule: the thesis left failures out of all three)
  std::size_t sequences = 0;
};
Rates rates_of(const std::vector<Verdict>& verdicts);

// 100 (x_d - x_c) / x_d, 0.00 when the candidate lies inside the default CI (proximal),
// nullopt when the candidate failed. Positive means the candidate has the smaller error.
std::optional<double> error_reduction(const Measurement& candidate,
                                      const DefaultInterval& reference);

struct CandidateScore {
  std::string name;
  std::vector<Measurement> measurements;  // one per reference sequence, same order
  std::vector<Verdict> verdicts;
  std::vector<std::optional<double>> error_reductions;
  Rates rates;
};

// Scores each candidate on every reference sequence (measurements in the references' order).
CandidateScore score_candidate(std::string name, std::vector<Measurement> measurements,
                               const std::vector<DefaultInterval>& references);

}  // namespace slamtune::method
