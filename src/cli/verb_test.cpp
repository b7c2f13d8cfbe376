// slamtune test: one step of a study file, resumable (earlier steps must be stored).
#include <iostream>

#include "cli/verb_registry.hpp"
#include "method/study_commands.hpp"

namespace {

const slamtune::cli::VerbRegistrar reg{
    45, "test", [](CLI::App& app, int& exit_code) {
      struct Args {
        std::string file;
        std::string name = "test";
        slamtune::method::StudyRunOptions run;
      };
      auto args = std::make_shared<Args>();
      auto* sub = app.add_subcommand(
          "test",
          "Run a test step: selected configs on the test sequences -> rates and error reduction");
      sub->add_option("file", args->file, "study file (YAML)")->required();
      sub->add_option("--name", args->name, "the step's name in the file")->capture_default_str();
      sub->add_option("--storage", args->run.storage, "storage URL (default: the file's storage:)");
      sub->add_option("--jobs,-j", args->run.jobs, "parallel runs (default: the file's workers:)");
      sub->add_option("--work", args->run.work_root, "folder for run workdirs");
      sub->add_flag("--quiet", args->run.quiet_progress, "no progress bar");
      sub->callback([args, &exit_code] {
        args->run.only_step = args->name;
        exit_code = slamtune::method::run_study(args->file, args->run, std::cout);
      });
    }};

}  // namespace
