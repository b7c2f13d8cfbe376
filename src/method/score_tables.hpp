#pragma once
// The input tables of `slamtune rates` and `slamtune spearman`, so results obtained elsewhere
// (the thesis's tables, another tool's runs) go through the code that scores a study's runs.
//
// DEFAULT.csv, one row per sequence, either `sequence,lower,upper` (optionally a `mean` column;
// without it x_d is the midpoint) or `sequence,mean,std,n` (interval by Student t or z). A header
// row naming the columns is optional; without one, 3 columns mean lower,upper and 4 mean
// mean,std,n.
//
// CANDIDATES.csv: a header `config,<sequence>,<sequence>,...` naming sequences of DEFAULT.csv,
// then one row per config. A cell is one run's ATE, `0` or empty for a failed run (the thesis
// wrote failures as 0), or `mean/lower/upper` for a mean over runs with its own CI.
//
// Sweep CSV of `slamtune spearman`: rows `parameter,value,ATE` (header optional), ATE empty or
// `failed` for a failed run; several rows per value are averaged (the thesis's repeats).

#include <string>
#include <vector>

#include "analysis/sensitivity_analysis.hpp"
#include "core/statistics.hpp"
#include "method/rates.hpp"

namespace slamtune::method {

std::vector<DefaultInterval> read_default_intervals(const std::string& path,
                                                    IntervalKind kind = IntervalKind::student_t);

std::vector<CandidateScore> read_and_score_candidates(
    const std::string& path, const std::vector<DefaultInterval>& references);

std::vector<analysis::SweepObservation> read_sweep(const std::string& path);

}  // namespace slamtune::method
