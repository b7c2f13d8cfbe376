// slamtune worker: claims queued runs of a study in shared storage, runs them, stores results.
#include <iostream>

#include "cli/verb_registry.hpp"
#include "exec/worker_command.hpp"

namespace {

const slamtune::cli::VerbRegistrar reg{
    48, "worker", [](CLI::App& app, int& exit_code) {
      auto options = std::make_shared<slamtune::exec::WorkerOptions>();
      auto study = std::make_shared<std::string>();
      auto* sub = app.add_subcommand(
          "worker",
          "Claim and run queued runs of a study in shared storage (PostgreSQL for several "
          "machines); exits when idle");
      sub->add_option("--storage", options->storage, "storage URL of the study")->required();
      sub->add_option("--study", *study, "the study to serve (default: any with queued runs)");
      sub->add_option("--jobs,-j", options->jobs, "runs at once")
          ->check(CLI::PositiveNumber)
          ->capture_default_str();
      sub->add_option("--idle-exit", options->idle_exit_seconds,
                      "exit after this many seconds without a run")
          ->check(CLI::NonNegativeNumber)
          ->capture_default_str();
      sub->add_option("--path-map", options->path_map,
                      "FROM=TO: this machine sees the driver's path FROM at TO (repeatable)");
      sub->add_option("--work", options->work_root,
                      "folder for run workdirs (default: the study's, beside its study file)");
      sub->add_flag("--quiet", options->quiet, "no line per finished run");
      sub->callback([options, study, &exit_code] {
        if (!study->empty()) options->study = *study;
        exit_code = slamtune::exec::run_worker(*options, std::cout);
      });
    }};

}  // namespace
