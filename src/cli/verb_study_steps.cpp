// slamtune baseline | sensitivity | train | select | validate | test: each runs one step of a
// study file, resumably (the steps before it must already be stored). The verbs differ only in
// their name and help text, so they are registered from one table rather than copies.
#include <array>
#include <iostream>
#include <memory>
#include <string>

#include "cli/verb_registry.hpp"
#include "method/study_commands.hpp"

namespace {

struct StepVerb {
  int order;
  const char* name;
  const char* description;
};

constexpr std::array kStepVerbs{
    StepVerb{41, "baseline",
             "Run the baseline step of a study: the default config N times per sequence -> mean, "
             "std, CI"},
    StepVerb{42, "sensitivity",
             "Run the sensitivity step: one-at-a-time sweep, Spearman rho, p-value, bootstrap CI, "
             "placebo check"},
    StepVerb{43, "train",
             "Run a train step: an optimiser on the training sequence(s) within its budget"},
    StepVerb{44, "select",
             "Run the select step: trained configs with training ATE <= l_d and no failure (eq. "
             "4.1)"},
    StepVerb{45, "validate",
             "Run the validate step: race the selected configs against the default on "
             "validation sequences (Wilcoxon signed-rank, Holm) until each is decided"},
    StepVerb{46, "test",
             "Run a test step: selected configs on the test sequences -> rates and error "
             "reduction"},
};

void add_step_verb(CLI::App& app, int& exit_code, const StepVerb& verb) {
  struct Args {
    std::string file;
    std::string name;
    slamtune::method::StudyRunOptions run;
  };
  auto args = std::make_shared<Args>();
  args->name = verb.name;  // by default the step whose name is the verb's
  auto* sub = app.add_subcommand(verb.name, verb.description);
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
}

struct RegisterStepVerbs {
  RegisterStepVerbs() {
    for (const StepVerb& verb : kStepVerbs) {
      slamtune::cli::VerbRegistrar{verb.order, verb.name, [verb](CLI::App& app, int& exit_code) {
                                     add_step_verb(app, exit_code, verb);
                                   }};
    }
  }
};

const RegisterStepVerbs register_step_verbs;

}  // namespace
