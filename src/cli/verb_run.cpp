// slamtune run: one config of a target, N times on one sequence, with the ATE statistics over
// the successful runs and the count of every outcome. Runs go to a study storage, so a killed
// `run` continues with --resume.
#include <fmt/format.h>

#include <iostream>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "core/statistics.hpp"
#include "exec/run_job.hpp"

namespace {

struct RunVerbOptions {
  slamtune::exec::RunJobOptions job;
  bool json = false;
  std::string progress = "auto";
  std::string interval = "log-t";
};

const slamtune::cli::VerbRegistrar reg{
    30, "run", [](CLI::App& app, int& exit_code) {
      auto options = std::make_shared<RunVerbOptions>();
      auto& job = options->job;
      auto* sub = app.add_subcommand(
          "run",
          "Run one config of a SLAM target N times on a sequence; print ATE mean, std and 95% CI "
          "over the successful runs and the count of each outcome (failures are never scored)");
      sub->add_option("--target", job.target_file, "target description (YAML)")->required();
      sub->add_option("--sequence", job.sequence,
                      "sequence folder (KITTI odometry or raw layout, or ASL: a folder with mav0/)")
          ->required();
      sub->add_option("--frames", job.frames, "frame range A:B (half-open, e.g. 0:120)");
      sub->add_option("--rectify-alpha", job.sequence_options.rectify_alpha,
                      "ASL sequences: how much of the distorted images rectification keeps, 0 "
                      "(only pixels both cameras see) to 1 (every pixel)")
          ->check(CLI::Range(0.0, 1.0))
          ->capture_default_str();
      sub->add_option("--gt-offset", job.ground_truth_association.offset,
                      "ASL sequences: seconds added to the frames' stamps before they are "
                      "associated with the ground truth's")
          ->capture_default_str();
      sub->add_option("--gt-max-diff", job.ground_truth_association.max_diff,
                      "ASL sequences: largest stamp difference of a frame and its ground-truth "
                      "pose, seconds (default: evo's 0.01)")
          ->check(CLI::PositiveNumber);
      sub->add_option("--set", job.assignments, "parameter value name=value (repeatable)");
      sub->add_option("--repeats", job.repeats, "runs of the config, each with its own seed")
          ->default_val(1);
      sub->add_option("--interval", options->interval,
                      "ATE interval: log-t (default: t on log ATE, transformed back, never below "
                      "0), bootstrap (BCa), t (Student t, the thesis's rule) or z")
          ->default_val("log-t");
      sub->add_option("--seed", job.seed, "base seed; repeat i uses derive_seed(seed, i)")
          ->default_val(1);
      sub->add_option("--storage", job.storage, "sqlite:PATH keeps the runs (resumable)")
          ->default_val("sqlite::memory:");
      sub->add_option("--study", job.study, "study name inside the storage")->default_val("run");
      sub->add_option("--jobs", job.jobs, "runs in parallel (0 = number of cores)")->default_val(0);
      sub->add_flag("--resume", job.resume, "continue the runs of this config already stored");
      sub->add_option("--workdir", job.work_root,
                      "folder of the run workdirs (default: PATH.runs/STUDY beside the "
                      "database, or a temporary folder)");
      sub->add_option("--align", job.alignment, "ATE alignment: se3, sim3, scale, origin, none")
          ->default_val("se3");
      sub->add_option("--progress", options->progress, "auto, bar, lines or none")
          ->default_val("auto");
      sub->add_flag("--json", options->json, "print the result as JSON");
      sub->callback([options, &exit_code] {
        using slamtune::exec::ProgressMode;
        auto& job_options = options->job;
        const auto interval = slamtune::parse_interval_kind(options->interval);
        if (!interval) {
          throw slamtune::InputError("--interval", 0,
                                     "'" + options->interval + "': use log-t, bootstrap, t or z");
        }
        job_options.interval = *interval;
        const std::string& p = options->progress;
        if (p == "auto")
          job_options.progress = ProgressMode::automatic;
        else if (p == "bar")
          job_options.progress = ProgressMode::bar;
        else if (p == "lines")
          job_options.progress = ProgressMode::lines;
        else if (p == "none")
          job_options.progress = ProgressMode::none;
        else
          throw slamtune::InputError("--progress", 0, "use auto, bar, lines or none");
        if (options->json && p == "auto") job_options.progress = ProgressMode::none;
        slamtune::exec::InterruptGuard interrupts;
        const auto result = slamtune::exec::run_job(job_options);
        if (options->json)
          std::cout << slamtune::exec::to_json(result).dump(2) << "\n";
        else
          std::cout << slamtune::exec::format_summary(result);
        if (result.report.cancelled)
          exit_code = 130;  // interrupted, as a shell reports Ctrl-C
        else
          exit_code = result.statistics.ok > 0 || result.statistics.unscored > 0
                          ? slamtune::kExitOk
                          : slamtune::kExitFailure;
      });
    }};

}  // namespace
