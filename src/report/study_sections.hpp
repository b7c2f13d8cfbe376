#pragma once
// The report's sections that other pages show too (the live dashboard of `slamtune serve`):
// the recommendation, Spearman's rho with the sweeps, the convergence figure, a test step's
// rates, and a top view of runs against ground truth. write_study_report() is made of them, so
// the report and the dashboard say the same things in the same words.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "method/study_results.hpp"
#include "report/html_page.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::report {

// Where figures are drawn: SVG always (inlined in pages), PNG beside it when asked for.
struct FigureFiles {
  std::filesystem::path dir;
  bool png = true;
};

// Draws `name`.svg (and .png) in files.dir with `draw(path)`; the figure holds the SVG text.
Figure draw_figure(const FigureFiles& files, const std::string& name, const std::string& caption,
                   const std::function<void(const std::filesystem::path&)>& draw);

// Which config to use, or why there is no answer yet (the study's last validate/test steps).
// With `trajectories`, a recommended config's held-out evidence is also drawn there: per test
// sequence the ground truth against the default's and the config's estimates, side by side.
Section recommendation_section(const studyfile::StudyFile& file,
                               const method::StudyResults& results,
                               const FigureFiles* trajectories = nullptr);
// Spearman's rho per parameter, failing values, the rho and sweep figures; nullopt without a
// sensitivity step with results.
std::optional<Section> sensitivity_section(const method::StudyResults& results,
                                           const FigureFiles& files);
// Best objective so far of every train step, against runs and run time.
Figure convergence_figure(const studyfile::StudyFile& file, const method::StudyResults& results,
                          const FigureFiles& files);
// A test step's rates, error reductions and runs, with the CI figure; a step with no candidate
// says why instead of showing empty tables (why_nothing_was_tested).
Section test_section(const studyfile::StudyFile& file, const method::StudyResults& results,
                     const method::TestResult& test, const FigureFiles& files);
// Why a test step holds no candidate, in one sentence: the race before it kept the default, the
// selection was empty, or it has not run.
std::string why_nothing_was_tested(const studyfile::StudyFile& file,
                                   const method::StudyResults& results,
                                   const method::TestResult& test);

// One run to draw in a top view, under a label.
struct TopViewRun {
  std::string label;
  const method::RunView* run = nullptr;
};
// Ground truth of `sequence` (from the study file) against each run's estimate, SE(3)-aligned;
// or, when nothing can be drawn, the reason in words (no ground truth, trajectory gone, ...).
std::variant<Figure, std::string> top_view_figure(const studyfile::StudyFile& file,
                                                  const std::string& sequence,
                                                  const std::vector<TopViewRun>& runs,
                                                  const FigureFiles& files);

}  // namespace slamtune::report
