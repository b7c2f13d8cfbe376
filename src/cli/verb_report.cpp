// slamtune report: one self-contained HTML page with every table and plot of a study.
#include <iostream>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "method/study_commands.hpp"
#include "report/study_report.hpp"

namespace {

const slamtune::cli::VerbRegistrar reg{
    71, "report", [](CLI::App& app, int& exit_code) {
      struct Args {
        std::string file, out, storage;
        bool no_trajectories = false;
      };
      auto args = std::make_shared<Args>();
      auto* sub = app.add_subcommand(
          "report", "Write OUT/index.html: every table and figure of a study in one page");
      sub->add_option("file", args->file, "study file (YAML)")->required();
      sub->add_option("--out", args->out, "output folder")->required();
      sub->add_option("--storage", args->storage, "storage URL (default: the file's storage:)");
      sub->add_flag("--no-trajectories", args->no_trajectories, "skip the trajectory top views");
      sub->callback([args, &exit_code] {
        const auto file = slamtune::studyfile::load_study_file(args->file);
        const auto results = slamtune::method::load_study_results(file, args->storage);
        slamtune::report::ReportOptions options;
        options.trajectories = !args->no_trajectories;
        const auto page = slamtune::report::write_study_report(file, results, args->out, options);
        std::cout << "report: " << page.string() << "\n";
        exit_code = slamtune::kExitOk;
      });
    }};

}  // namespace
