#include "report/study_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

#include "core/input_error.hpp"
#include "dataset/stereo_sequence.hpp"
#include "method/recommendation.hpp"
#include "report/exports.hpp"
#include "report/html_page.hpp"
#include "report/pareto_report.hpp"
#include "report/plots.hpp"
#include "report/study_sections.hpp"
#include "report/study_tables.hpp"
#include "studyfile/study_sequence.hpp"
#include "target/pose_frames.hpp"
#include "traj/ape.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::report {

namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Figure figure(const std::filesystem::path& dir, const std::string& name, const std::string& caption,
              const std::function<void(const std::filesystem::path&)>& draw) {
  return draw_figure({dir, true}, name, caption, draw);
}

Table cut(Table table, std::size_t max_rows, std::vector<std::string>& notes) {
  if (table.rows.size() > max_rows) {
    notes.push_back(fmt::format("Table {} shows its first {} of {} rows; the exports hold all.",
                                table.name, max_rows, table.rows.size()));
    table.rows.resize(max_rows);
  }
  return table;
}

}  // namespace

Figure draw_figure(const FigureFiles& files, const std::string& name, const std::string& caption,
                   const std::function<void(const std::filesystem::path&)>& draw) {
  draw(files.dir / (name + ".svg"));
  if (files.png) draw(files.dir / (name + ".png"));
  return {caption, read_text(files.dir / (name + ".svg")), {}};
}

namespace {

// The poses of a stamped ground truth from time `first` to `last` (seconds).
traj::Trajectory truth_between(const traj::Trajectory& truth, double first, double last) {
  const auto begin = std::lower_bound(truth.stamps.begin(), truth.stamps.end(), first);
  const auto end = std::upper_bound(truth.stamps.begin(), truth.stamps.end(), last);
  return truth.slice(static_cast<std::size_t>(begin - truth.stamps.begin()),
                     static_cast<std::size_t>(end - begin));
}

}  // namespace

// Each run's estimate against the ground truth of the frames it tracked, paired the way the
// run's ATE was (target::frames_of_poses: by stamp, or the first frames for KITTI output), then
// SE(3)-aligned; everything re-anchored at the range's first ground-truth pose.
std::variant<Figure, std::string> top_view_figure(const studyfile::StudyFile& file,
                                                  const std::string& sequence,
                                                  const std::vector<TopViewRun>& runs,
                                                  const FigureFiles& files) {
  const auto* entry = file.find_sequence(sequence);
  if (!entry) return fmt::format("the study file names no sequence '{}'", sequence);
  std::vector<std::string> skipped;
  try {
    const auto whole =
        dataset::open_stereo_sequence(entry->path, {}, studyfile::sequence_options(*entry));
    if (!whole.ground_truth)
      return fmt::format("sequence {} ({}) has no ground truth", sequence, entry->path.string());
    // KITTI: a pose per frame; ASL: a stamped body-frame trajectory (EuRoC CSV, ~200 Hz).
    const bool stamped = whole.ground_truth_stamped;
    const auto gt_all = traj::read_trajectory(
        *whole.ground_truth,
        stamped ? traj::TrajectoryFormat::euroc : traj::TrajectoryFormat::kitti, {},
        [](const std::string&) {});
    std::vector<TopViewSeries> series;
    traj::Trajectory truth;
    // Runs mostly share a frame range: open the sequence once per range.
    std::map<std::pair<std::size_t, std::size_t>, target::SequenceRef> ranges;
    for (const auto& [label, run] : runs) {
      if (!run || run->trajectory.empty()) {
        skipped.push_back(label + ": the run stored no trajectory");
        continue;
      }
      if (!std::filesystem::exists(run->trajectory)) {
        skipped.push_back(label + ": its trajectory " + run->trajectory + " is gone");
        continue;
      }
      const auto first = static_cast<std::size_t>(run->first_frame);
      const auto end = static_cast<std::size_t>(run->end_frame);
      if (end <= first || (!stamped && end > gt_all.size())) {
        skipped.push_back(label + ": its frame range is outside the ground truth");
        continue;
      }
      auto [at, added] = ranges.try_emplace({first, end});
      if (added) {
        // As the runs were scored: the entry's rectification and ground-truth association.
        at->second =
            studyfile::open_study_sequence(*entry, entry->path, {first, end}, file.path.string());
      }
      const target::SequenceRef& range = at->second;
      auto estimate = target::read_run_estimate(run->trajectory, traj::TrajectoryFormat::automatic);
      const auto paired = target::frames_of_poses(estimate, range);
      const auto* frame_of = std::get_if<std::vector<std::size_t>>(&paired);
      if (!frame_of || frame_of->size() < 3) {
        skipped.push_back(label + ": fewer than 3 of its poses pair with ground-truth frames");
        continue;
      }
      auto pairs = target::pair_with_ground_truth(gt_all, range, estimate, *frame_of);
      auto& reference = pairs.reference;
      estimate = std::move(pairs.estimate);
      // The range's first ground-truth pose: by index (KITTI), or the first paired one (ASL).
      const Eigen::Isometry3d anchor =
          stamped ? reference.pose(0).inverse() : gt_all.pose(first).inverse();
      transform_in_place(reference, anchor);
      traj::ApeOptions ape;
      ape.alignment = traj::AlignmentType::se3;
      ape.association.force_index = true;
      const auto result = traj::evaluate_ape(reference, estimate, ape);
      traj::apply_alignment(estimate, result.alignment);
      auto slice = stamped ? truth_between(gt_all, range.times.front(), range.times.back())
                           : gt_all.slice(first, end - first);
      transform_in_place(slice, anchor);
      if (truth.empty() || slice.size() > truth.size()) truth = std::move(slice);
      series.push_back(
          {fmt::format("{} (ATE {:.3f} m)", label, result.stats.rmse), std::move(estimate)});
    }
    if (series.empty()) {
      return skipped.empty() ? std::string("no run to draw")
                             : fmt::format("{}", fmt::join(skipped, "; "));
    }
    const std::string name = "top_view_" + sequence;
    return draw_figure(
        files, name,
        fmt::format("Top view of {}: ground truth against the estimates (SE(3)-aligned)", sequence),
        [&](const std::filesystem::path& f) {
          plot_top_view(truth, series, fmt::format("{}: top view", sequence), f);
        });
  } catch (const std::exception& e) {
    // A run's files may have been cleaned up; the tables still stand.
    return fmt::format("cannot read the files: {}", e.what());
  }
}

namespace {

// Which interval rule a step used, in words a reader can check.
std::string interval_rule_text(IntervalKind kind, double level) {
  const char* what = "";
  switch (kind) {
    case IntervalKind::student_t:
      what = "Student t on the mean (the thesis's rule; symmetric, can go below 0 with few runs)";
      break;
    case IntervalKind::normal_z:
      what = "normal z on the mean";
      break;
    case IntervalKind::log_t:
      what =
          "log-t: Student t on log ATE, transformed back (an interval of the geometric mean, "
          "shown as the mean column; always positive)";
      break;
    case IntervalKind::bootstrap:
      what = "BCa bootstrap of the mean (2000 resamples)";
      break;
  }
  return fmt::format("Interval rule: {} at {:.0f} %.", what, 100.0 * level);
}

// The fANOVA of one train step beside Spearman's rho: what it decomposed, where the two
// disagree, the bars and the table of main and pairwise effects.
Section importance_section(const method::TrainResult& train, const method::StudyResults& results,
                           const std::filesystem::path& figures, const ReportOptions& options,
                           std::vector<std::string>& notes) {
  Section s{fmt::format("Importance with interactions (fANOVA): '{}'", train.name), {}, {}, {}};
  const auto importance = method::train_step_importance(train);
  if (!importance.ate.decomposed() && !importance.failure.decomposed()) {
    s.paragraphs.push_back(fmt::format("Not decomposed: {}.", importance.ate.unavailable));
    return s;
  }
  s.paragraphs.push_back(fmt::format(
      "Random forests fitted to the {} finished full-fidelity trials of '{}', decomposed by "
      "fANOVA (Hutter, Hoos & Leyton-Brown 2014) over the space the step tuned: each "
      "parameter's main effect and each pair's interaction as a fraction of the variance, mean "
      "and std over the trees. Failures are not numbers: the ATE forest sees the successful "
      "trials only (log objective), a second forest decomposes whether a trial failed. "
      "Spearman's rho moves one parameter with the others at default; fANOVA averages over "
      "every config the optimiser tried.",
      importance.trials, train.name));
  for (const auto* shares : {&importance.ate, &importance.failure}) {
    const char* what = shares == &importance.ate ? "ATE" : "Failures";
    s.paragraphs.push_back(
        shares->decomposed()
            ? fmt::format("{}: {}; main effects and pairs explain {:.0f} % of its variance (the "
                          "rest: higher orders and noise).",
                          what, shares->response, 100.0 * shares->explained())
            : fmt::format("{}: not decomposed: {}.", what, shares->unavailable));
  }
  if (!importance.recorded_space) {
    s.paragraphs.push_back(
        "This step was stored before its space was recorded: bounds and categories come from "
        "the trials' own values, on a linear scale.");
  }
  const auto* sensitivity = results.sensitivity ? &*results.sensitivity : nullptr;
  for (const auto& verdict :
       analysis::importance_verdicts(importance, method::sensitivity_influences(results))) {
    s.paragraphs.push_back("Against Spearman: " + verdict);
  }
  s.figures.push_back(figure(
      figures, "importance_" + train.name,
      "Spearman's |rho| one at a time, and fANOVA's shares of the variance (main effects and "
      "the largest pairs, std over trees)",
      [&](const std::filesystem::path& f) { plot_importance(importance, sensitivity, f); }));
  s.tables.push_back(cut(importance_table(importance), options.max_rows_in_page, notes));
  return s;
}

}  // namespace

namespace {

// The test step `rec` was measured on, and the recommended config's place in it.
std::optional<std::pair<const method::TestResult*, std::size_t>> tested_recommendation(
    const method::StudyResults& results, const method::Recommendation& rec) {
  if (!rec.use_config || !rec.candidate || rec.test_step.empty()) return std::nullopt;
  for (const auto& test : results.tests) {
    if (test.name != rec.test_step) continue;
    for (std::size_t c = 0; c < test.candidates.size(); ++c) {
      if (test.candidates[c].config.key == rec.candidate->key) return std::pair{&test, c};
    }
  }
  return std::nullopt;
}

// Per test sequence: the ground truth against the default's first baseline run and the
// recommended config's first test run (the same seed), side by side.
void add_held_out_trajectories(const studyfile::StudyFile& file,
                               const method::StudyResults& results,
                               const method::Recommendation& rec, const FigureFiles& files,
                               Section& section) {
  const auto tested = tested_recommendation(results, rec);
  if (!tested || !results.baseline) return;
  const auto& [test, index] = *tested;
  const auto& candidate = test->candidates[index];
  std::vector<std::string> missing;
  for (std::size_t i = 0; i < test->references.size(); ++i) {
    const auto& sequence = test->references[i].sequence;
    std::vector<TopViewRun> runs;
    const auto b = results.baseline->sequences.find(sequence);
    if (b != results.baseline->sequences.end() && !b->second.runs.empty())
      runs.push_back({"default", &b->second.runs.front()});
    if (i < candidate.run_views.size() && !candidate.run_views[i].empty())
      runs.push_back({"recommended " + candidate.score.name, &candidate.run_views[i].front()});
    auto drawn = top_view_figure(file, sequence, runs, files);
    if (auto* f = std::get_if<Figure>(&drawn)) {
      f->caption = fmt::format(
          "Held-out test sequence {}: ground truth, the default and the "
          "recommended config (first seed, SE(3)-aligned)",
          sequence);
      section.figures.push_back(std::move(*f));
    } else {
      missing.push_back(fmt::format("{}: {}", sequence, std::get<std::string>(drawn)));
    }
  }
  section.figures_in_a_row = true;
  if (!missing.empty())
    section.paragraphs.push_back(
        fmt::format("Trajectories not drawn: {}.", fmt::join(missing, "; ")));
}

}  // namespace

namespace {

std::vector<std::string> validation_paragraphs(const method::ValidationResult& validation) {
  if (validation.trade_off) {
    const auto& race = *validation.trade_off;
    return {fmt::format(
        "{} look(s) of {} done{}; each candidate still in the race and the default run the same "
        "seeds on {}. A candidate may trade accuracy for speed: it survives when its ATE is "
        "shown at most {:g} % above the default's (or below it) and its {} shown lower, each "
        "with Wilcoxon's signed-rank test across the {} sequences of their per-sequence mean "
        "log ratios, Holm-adjusted over the candidates, below {:.3g} (alpha over the looks). "
        "Which survivor is recommended: prefer {}.",
        race.looks_done, race.looks_planned, validation.done ? "" : " (not finished)",
        fmt::join(validation.sequences, ", "), 100.0 * race.margin,
        validation.speed ? studyfile::to_string(*validation.speed) : "cost",
        validation.sequences.size(), race.threshold, studyfile::to_string(validation.prefer))};
  }
  const auto& race = validation.race;
  std::vector<std::string> out = {fmt::format(
      "{} look(s) of {} done{}; each candidate still in the race and the default run the same "
      "seeds on {}. The claim is about sequences, so the sequence is the unit of evidence: per "
      "sequence the mean log ratio of the default's ATE to the candidate's over the seeds, and "
      "Wilcoxon's signed-rank test across the {} sequences (the smallest p they can give is "
      "2^-{}); seeds only reduce each sequence's noise.",
      race.looks_done, race.looks_planned, validation.done ? "" : " (not finished)",
      fmt::join(validation.sequences, ", "), validation.sequences.size(),
      validation.sequences.size())};
  if (race.deterministic) {
    out.push_back(
        "The target is deterministic: every config's first two repeats on every validation "
        "sequence gave bit-identical trajectories, so each sequence is one observation; further "
        "seeds were not run.");
  } else if (race.default_deterministic_sequences > 0 || race.looks_dropped > 0) {
    out.push_back(fmt::format(
        "The default was deterministic on {} of {} sequences (its first two repeats were "
        "copies; further repeats not run){}.",
        race.default_deterministic_sequences, validation.sequences.size(),
        race.looks_dropped > 0
            ? fmt::format("; {} look(s) dropped, as they would only have added copies",
                          race.looks_dropped)
            : ""));
  }
  return out;
}

}  // namespace

Section recommendation_section(const studyfile::StudyFile& file,
                               const method::StudyResults& results,
                               const FigureFiles* trajectories) {
  Section answer{"Recommendation", {}, {}, {}};
  try {
    const auto rec = method::recommend(file, results);
    answer.paragraphs = method::recommendation_lines(rec);
    if (trajectories) add_held_out_trajectories(file, results, rec, *trajectories, answer);
  } catch (const InputError& e) {
    answer.paragraphs.push_back(
        "No recommendation: no config has been shown to be better than the default on "
        "sequences the tuning never saw. The trained configs below are the best on training "
        "only; do not use one on that basis.");
    answer.paragraphs.push_back(e.what());
  }
  return answer;
}

std::optional<Section> sensitivity_section(const method::StudyResults& results,
                                           const FigureFiles& files) {
  if (!results.sensitivity || results.sensitivity->influences.empty()) return std::nullopt;
  const auto& sens = *results.sensitivity;
  Section s{"Sensitivity: Spearman's rho per parameter",
            {"One-at-a-time sweep, all other parameters at default; rho between value and mean "
             "ATE, ranked by |rho|, with a p-value (exact permutation for n <= 10, else t) and "
             "a 95% percentile bootstrap interval. Failed runs are outcomes, never numbers: "
             "rho_failure_aware ranks every run with failures worst (tied), and a parameter "
             "whose values make runs fail is marked 'fails at K of N values'."},
            {sensitivity_table(sens)},
            {}};
  // The values at which runs failed, with their failure rate (every value: the exports).
  auto failing = sensitivity_points_table(sens);
  failing.title = "Swept values at which runs failed (failure rate per value)";
  std::erase_if(failing.rows, [](const auto& row) {
    const auto* failures = std::get_if<std::int64_t>(&row[4]);
    return !failures || *failures == 0;
  });
  if (!failing.rows.empty()) s.tables.push_back(std::move(failing));
  s.figures.push_back(draw_figure(files, "sensitivity", "Spearman's rho with bootstrap CIs",
                                  [&](const auto& f) { plot_sensitivity(sens, f); }));
  s.figures.push_back(draw_figure(files, "sweeps", "Mean ATE against each swept value",
                                  [&](const auto& f) { plot_sweeps(sens, f); }));
  return s;
}

Figure convergence_figure(const studyfile::StudyFile& file, const method::StudyResults& results,
                          const FigureFiles& files) {
  return draw_figure(files, "convergence",
                     "Best objective so far against runs and against run time",
                     [&](const auto& f) { plot_convergence(results.trains, file.workers, f); });
}

std::string why_nothing_was_tested(const studyfile::StudyFile& file,
                                   const method::StudyResults& results,
                                   const method::TestResult& test) {
  // The validate step before this test step, if any: its survivors are what the test tests.
  const studyfile::ValidateStep* validate = nullptr;
  bool found = false;
  for (const auto& step : file.steps) {
    if (const auto* t = std::get_if<studyfile::TestStep>(&step); t && t->name == test.name) {
      found = true;
      break;
    }
    if (const auto* v = std::get_if<studyfile::ValidateStep>(&step)) validate = v;
  }
  if (!found) return fmt::format("the study file has no test step '{}'", test.name);
  if (validate) {
    for (const auto& v : results.validations) {
      if (v.name != validate->name) continue;
      if (!v.done) {
        return fmt::format(
            "the validation race '{}' before it has not finished; the survivors "
            "it finds are what this step tests",
            v.name);
      }
      return fmt::format(
          "nothing was tested: the validation race '{}' kept the default (no candidate beat it "
          "with evidence across its {} sequences), so there is no candidate to measure on "
          "these sequences; the default's own runs on them are in the baseline table",
          v.name, v.sequences.size());
    }
    return fmt::format("the validation race '{}' before it has not run", validate->name);
  }
  if (results.selection && results.selection->empty()) {
    return "nothing was tested: no trained config passed eq. 4.1 (training ATE <= l_d on every "
           "training sequence, no failed run), and the select step has no 'fallback: best'";
  }
  return "the step has not run yet";
}

Section test_section(const studyfile::StudyFile& file, const method::StudyResults& results,
                     const method::TestResult& test, const FigureFiles& files) {
  const std::string heading = fmt::format("Test '{}' ({} run{} per sequence)", test.name,
                                          test.repeats, test.repeats == 1 ? "" : "s");
  if (test.candidates.empty()) {
    // Empty tables would look like a result; say what happened instead.
    const auto why = why_nothing_was_tested(file, results, test);
    return {heading,
            {fmt::format("{}{}.",
                         static_cast<char>(std::toupper(static_cast<unsigned char>(why.front()))),
                         why.substr(1))},
            {},
            {}};
  }
  Section s{heading,
            {"optimal: candidate (CI) below the default's lower bound; under-performing: above "
             "its upper bound; proximal otherwise; failure counted apart."},
            {rates_table(test), error_reduction_table(test), test_runs_table(test)},
            {}};
  for (const auto& step : file.steps) {
    const auto* t = std::get_if<studyfile::TestStep>(&step);
    if (t && t->name == test.name && t->repeats > 1) {
      s.paragraphs.push_back(interval_rule_text(t->interval, t->level));
      const auto warning = interval_warning(t->repeats, t->interval);
      if (!warning.empty()) s.paragraphs.push_back("Warning: " + warning + ".");
    }
  }
  if (!test.candidates.empty()) {
    s.figures.push_back(
        draw_figure(files, "test_" + test.name,
                    "Candidates against the default's CI per sequence (thesis Fig. 4.1)",
                    [&](const auto& f) { plot_test_intervals(test, f); }));
  }
  return s;
}

namespace {

// The page's summary: the placebo check, the tuned parameters, what passed eq. 4.1, and each
// tested candidate's rates (with a warning when it did worse than the default).
Section summary_section(const method::StudyResults& results) {
  Section summary{"Summary", {}, {}, {}};
  if (results.sensitivity && results.sensitivity->placebo_significant) {
    summary.paragraphs.push_back(
        fmt::format("Placebo check: parameter {} (ignored by the target) came out {}.",
                    results.sensitivity->placebo,
                    *results.sensitivity->placebo_significant
                        ? "SIGNIFICANT - the sensitivity sweep is too noisy to trust; add repeats"
                        : "not significant, as it must"));
  }
  if (results.sensitivity && !results.sensitivity->selected.empty()) {
    summary.paragraphs.push_back(fmt::format("Parameters tuned (top k by |rho|): {}.",
                                             fmt::join(results.sensitivity->selected, ", ")));
  }
  if (results.selection) {
    const auto& selection = *results.selection;
    if (!selection.empty() && !selection.front().passed) {
      summary.paragraphs.push_back(fmt::format(
          "No trained config passed eq. 4.1 (training ATE <= l_d, no failure); the {} best were "
          "tested anyway (select: fallback: best).",
          selection.size()));
    } else {
      summary.paragraphs.push_back(
          fmt::format("{} trained config(s) passed eq. 4.1 (training ATE <= l_d, no failure).",
                      selection.size()));
    }
  }
  for (const auto& test : results.tests) {
    for (const auto& c : test.candidates) {
      const bool worse =
          c.score.rates.under_performing > 0 || c.score.rates.failure > 0 ||
          std::any_of(c.score.error_reductions.begin(), c.score.error_reductions.end(),
                      [](const auto& r) { return !r || *r < 0; });
      summary.paragraphs.push_back(fmt::format(
          "{} on test '{}': optimal {:.0f}%, proximal {:.0f}%, under-performing {:.0f}%, "
          "success {:.0f}%, failure {:.0f}%.{}",
          c.score.name, test.name, c.score.rates.optimal, c.score.rates.proximal,
          c.score.rates.under_performing, c.score.rates.success, c.score.rates.failure,
          worse ? " Worse than the default (or failed) on held-out data: not a result to use."
                : ""));
    }
  }
  if (summary.paragraphs.empty()) summary.paragraphs.push_back("No step has results yet.");
  return summary;
}

// The default config's reference intervals, with the interval rule and its warnings.
Section baseline_section(const studyfile::StudyFile& file, const method::StudyResults& results) {
  Section s{"Baseline: the default config's reference intervals",
            {"Failed runs are excluded from the statistics and counted apart."},
            {baseline_table(*results.baseline)},
            {}};
  for (const auto& step : file.steps) {
    const auto* baseline = std::get_if<studyfile::BaselineStep>(&step);
    if (!baseline) continue;
    s.paragraphs.push_back(interval_rule_text(baseline->interval, baseline->level));
    for (const auto& name : baseline->sequences) {
      const auto it = results.baseline->sequences.find(name);
      if (it == results.baseline->sequences.end()) continue;
      const auto& ci = it->second.summary.interval;
      const auto warning = interval_warning(ci.runs, baseline->interval);
      if (!warning.empty()) s.paragraphs.push_back(fmt::format("Warning, {}: {}.", name, warning));
      if (ci.runs >= 2 && ci.lower <= 0.0) {
        s.paragraphs.push_back(fmt::format(
            "Warning, {}: the lower bound l_d = {:.4f} is not above 0, so no ATE can pass eq. "
            "4.1 there; 'interval: log-t' gives an interval that stays positive.",
            name, ci.lower));
      }
    }
  }
  return s;
}

// The convergence figure and each train step's best trials (notes say where rows were cut).
Section training_section(const studyfile::StudyFile& file, const method::StudyResults& results,
                         const std::filesystem::path& figures, const ReportOptions& options,
                         std::vector<std::string>& notes) {
  Section s{"Training", {}, {}, {}};
  s.figures.push_back(convergence_figure(file, results, {figures, true}));
  for (const auto& train : results.trains) {
    s.paragraphs.push_back(
        fmt::format("{} ({}): {} trials, {} runs, {:.0f} s of run time summed over the runs{}.",
                    train.name, train.optimizer, train.trials.size(), train.runs, train.run_seconds,
                    train.done ? "" : " (not finished)"));
    // The page shows the best trials first; the exports keep the optimiser's order.
    s.tables.push_back(best_trials_table(train, options.max_rows_in_page));
    if (train.trials.size() > options.max_rows_in_page) {
      notes.push_back(
          fmt::format("Table train_{} shows its {} best of {} trials; the exports "
                      "hold all.",
                      train.name, options.max_rows_in_page, train.trials.size()));
    }
  }
  return s;
}

// An ablation's path: its table, the config without passengers, and its figure.
Section ablation_section(const method::AblationResult& ablation,
                         const std::filesystem::path& figures) {
  Section s{fmt::format("Ablation '{}': which changes carry the gain", ablation.name),
            {fmt::format("From the default to {}: at each stage every remaining single change "
                         "is tried on the same sequences x seeds and the one that helps most is "
                         "kept. A passenger is a change whose gain is not significant "
                         "(Bonferroni over the stage's tries, Holm along the path).",
                         ablation.target_from.empty() ? "the target" : ablation.target_from)},
            {ablation_table(ablation)},
            {}};
  if (ablation.path && ablation.path->without_passengers_vs_target) {
    s.paragraphs.push_back(fmt::format(
        "Without its passengers the config is {} (mean ATE {:.4f}, {:+.1f} % against the full "
        "target on the same runs).",
        config_key(*ablation.path->without_passengers),
        ablation.path->without_passengers_mean_ate.value_or(0.0),
        ablation.path->without_passengers_vs_target->reduction_percent));
  }
  if (ablation.path && !ablation.path->stages.empty()) {
    s.figures.push_back(figure(figures, "ablation_" + ablation.name,
                               "Mean ATE along the ablation path (grey: passengers)",
                               [&](const auto& f) { plot_ablation(ablation, f); }));
  }
  return s;
}

// The default's and the first candidate's trajectories on the first test step's sequences,
// drawn from above; nullopt when none could be drawn.
std::optional<Section> trajectories_section(const studyfile::StudyFile& file,
                                            const method::StudyResults& results,
                                            const std::filesystem::path& figures) {
  Section s{"Trajectories", {}, {}, {}};
  const auto& test = results.tests.front();
  for (std::size_t i = 0; i < test.references.size(); ++i) {
    const auto& sequence = test.references[i].sequence;
    std::vector<TopViewRun> runs;
    const auto b = results.baseline->sequences.find(sequence);
    if (b != results.baseline->sequences.end() && !b->second.runs.empty()) {
      runs.push_back({"default", &b->second.runs.front()});
    }
    if (!test.candidates.empty() && !test.candidates.front().run_views[i].empty()) {
      runs.push_back(
          {test.candidates.front().score.name, &test.candidates.front().run_views[i].front()});
    }
    auto drawn = top_view_figure(file, sequence, runs, {figures, true});
    if (auto* f = std::get_if<Figure>(&drawn)) s.figures.push_back(std::move(*f));
  }
  if (s.figures.empty()) return std::nullopt;
  return s;
}

}  // namespace

std::filesystem::path write_study_report(const studyfile::StudyFile& file,
                                         const method::StudyResults& results,
                                         const std::filesystem::path& out,
                                         const ReportOptions& options) {
  const auto figures = out / "figures";
  std::error_code ec;
  std::filesystem::create_directories(figures, ec);
  if (ec) throw InputError(out.string(), 0, "cannot create folder: " + ec.message());

  HtmlPage page;
  page.title = fmt::format("slamtune study '{}'", results.name);
  page.subtitle = fmt::format("study file {} - storage {}", file.path.string(), results.storage);

  // The study's answer comes first: one config, or keep the default, with the held-out
  // evidence. Without a race nothing has been shown to beat the default, and the page says so
  // before any trained config appears.
  const FigureFiles held_out_figures{figures, true};
  page.sections.push_back(
      recommendation_section(file, results, options.trajectories ? &held_out_figures : nullptr));

  page.sections.push_back(summary_section(results));

  std::vector<std::string> notes;
  if (results.baseline) {
    page.sections.push_back(baseline_section(file, results));
  }
  if (auto sensitivity = sensitivity_section(results, {figures, true})) {
    page.sections.push_back(std::move(*sensitivity));
  }
  if (!results.trains.empty()) {
    page.sections.push_back(training_section(file, results, figures, options, notes));
  }
  if (auto front = accuracy_speed_section(file, results, {figures, true})) {
    page.sections.push_back(std::move(*front));
  }
  for (const auto& train : results.trains) {
    page.sections.push_back(importance_section(train, results, figures, options, notes));
  }
  if (results.selection) {
    page.sections.push_back(
        {"Selection (thesis eq. 4.1)", {}, {selection_table(*results.selection)}, {}});
  }
  for (const auto& validation : results.validations) {
    page.sections.push_back(
        {fmt::format("Validation '{}': the race against the default", validation.name),
         validation_paragraphs(validation),
         {validation_table(validation)},
         {}});
  }
  for (const auto& ablation : results.ablations) {
    page.sections.push_back(ablation_section(ablation, figures));
  }
  for (const auto& test : results.tests) {
    page.sections.push_back(test_section(file, results, test, {figures, true}));
  }
  // When the first section drew the recommended config's held-out runs, this would repeat it.
  const bool drawn_first = !page.sections.front().figures.empty();
  if (options.trajectories && !drawn_first && !results.tests.empty() && results.baseline) {
    if (auto s = trajectories_section(file, results, figures))
      page.sections.push_back(std::move(*s));
  }
  if (!notes.empty()) page.sections.push_back({"Notes", notes, {}, {}});

  const auto path = out / "index.html";
  std::ofstream html(path, std::ios::binary);
  if (!html) throw InputError(path.string(), 0, "cannot write the report");
  html << render_html(page);
  return path;
}

ExportFormat parse_export_format(const std::string& text) {
  if (text == "csv") return ExportFormat::csv;
  if (text == "xlsx") return ExportFormat::xlsx;
  if (text == "json") return ExportFormat::json;
  throw InputError("--format", 0, fmt::format("'{}': use csv, xlsx or json", text));
}

std::vector<std::string> export_study(const method::StudyResults& results, ExportFormat format,
                                      const std::filesystem::path& out) {
  const auto tables = study_tables(results);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw InputError(out.string(), 0, "cannot create folder: " + ec.message());
  switch (format) {
    case ExportFormat::csv:
      return write_csv_tables(tables, out.string());
    case ExportFormat::xlsx: {
      const auto path = (out / (results.name + ".xlsx")).string();
      write_xlsx(tables, path);
      return {path};
    }
    case ExportFormat::json:
      break;
  }
  auto document = tables_json(tables);
  document["study"] = results.name;
  document["storage"] = results.storage;
  const auto path = (out / (results.name + ".json")).string();
  write_json(document, path);
  return {path};
}

}  // namespace slamtune::report
