#include "method/rates.hpp"

#include <stdexcept>

namespace slamtune::method {

std::string to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::optimal:
      return "optimal";
    case Verdict::proximal:
      return "proximal";
    case Verdict::under_performing:
      return "under-performing";
    case Verdict::failed:
      break;
  }
  return "failed";
}

Verdict classify(const Measurement& candidate, const DefaultInterval& reference) {
  if (candidate.failed()) return Verdict::failed;
  // For a single run lower == upper == value, so one rule covers both kinds of measurement.
  if (candidate.upper < reference.lower) return Verdict::optimal;
  if (candidate.lower > reference.upper) return Verdict::under_performing;
  return Verdict::proximal;
}

Rates rates_of(const std::vector<Verdict>& verdicts) {
  Rates rates;
  rates.sequences = verdicts.size();
  if (verdicts.empty()) return rates;
  std::size_t counts[4] = {0, 0, 0, 0};
  for (Verdict v : verdicts) ++counts[static_cast<int>(v)];
  const double scale = 100.0 / static_cast<double>(verdicts.size());
  rates.optimal = scale * static_cast<double>(counts[0]);
  rates.proximal = scale * static_cast<double>(counts[1]);
  rates.under_performing = scale * static_cast<double>(counts[2]);
  rates.failure = scale * static_cast<double>(counts[3]);
  rates.success = scale * static_cast<double>(counts[0] + counts[1]);
  return rates;
}

std::optional<double> error_reduction(const Measurement& candidate,
                                      const DefaultInterval& reference) {
  const Verdict verdict = classify(candidate, reference);
  if (verdict == Verdict::failed) return std::nullopt;
  if (verdict == Verdict::proximal || reference.mean == 0.0) return 0.0;
  return 100.0 * (reference.mean - candidate.value) / reference.mean;
}

CandidateScore score_candidate(std::string name, std::vector<Measurement> measurements,
                               const std::vector<DefaultInterval>& references) {
  if (measurements.size() != references.size()) {
    throw std::invalid_argument("score_candidate: one measurement per reference sequence");
  }
  CandidateScore score;
  score.name = std::move(name);
  for (std::size_t i = 0; i < references.size(); ++i) {
    score.verdicts.push_back(classify(measurements[i], references[i]));
    score.error_reductions.push_back(error_reduction(measurements[i], references[i]));
  }
  score.measurements = std::move(measurements);
  score.rates = rates_of(score.verdicts);
  return score;
}

}  // namespace slamtune::method
