#pragma once
// The study's figures, drawn through the plot layer and saved as SVG or PNG (by extension):
// the default's CI against the candidates per test sequence (thesis Figure 4.1), optimiser
// convergence (best so far against runs and against time), Spearman's rho per parameter with
// bootstrap CIs, fANOVA importance with interactions next to Spearman's, and trajectory top
// views (ground truth against estimate).

#include <filesystem>
#include <string>
#include <vector>

#include "method/step_importance.hpp"
#include "method/study_results.hpp"
#include "traj/trajectory.hpp"

namespace slamtune::report {

// One panel per test sequence: the default's [l_d, u_d] band and mean, each candidate's ATE
// (one run) or mean with CI (M runs); failed candidates are marked on the axis.
void plot_test_intervals(const method::TestResult& test, const std::filesystem::path& file);

// Best objective so far (full-fidelity trials) against target runs used and against run time
// (sum of run wall times / workers), one curve per train step.
void plot_convergence(const std::vector<method::TrainResult>& trains, std::size_t workers,
                      const std::filesystem::path& file);

// Bars of rho per parameter in rank order with bootstrap CI error bars; the placebo grey,
// significant parameters in colour, not significant ones pale.
void plot_sensitivity(const method::SensitivityResult& sensitivity,
                      const std::filesystem::path& file);

// Mean ATE against value for each swept parameter (one panel each).
void plot_sweeps(const method::SensitivityResult& sensitivity, const std::filesystem::path& file);

// Importance with interactions, one panel each: Spearman's |rho| per tuned parameter from the
// sensitivity step (pale: not significant; only with a sensitivity step), fANOVA's fractions
// of the variance of log ATE, and of the failures when they were decomposed. The fANOVA
// panels show the main effects, then the largest pairs (up to 5, those of at least 1 %), with
// the std over trees as error bars; every panel lists the parameters in the same order, so a
// parameter with no one-at-a-time effect that matters through a pair stands out.
void plot_importance(const analysis::StepImportance& importance,
                     const method::SensitivityResult* sensitivity,
                     const std::filesystem::path& file);

// Mean ATE along an ablation path: the default, then each kept change; passengers grey.
void plot_ablation(const method::AblationResult& ablation, const std::filesystem::path& file);

// Top view (x right, z forward: the KITTI camera frame) of ground truth and one or more
// estimates, each already expressed in the ground truth's frame.
struct TopViewSeries {
  std::string label;
  traj::Trajectory trajectory;
};
void plot_top_view(const traj::Trajectory& ground_truth,
                   const std::vector<TopViewSeries>& estimates, const std::string& title,
                   const std::filesystem::path& file);

}  // namespace slamtune::report
