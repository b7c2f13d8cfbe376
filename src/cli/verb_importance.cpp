// slamtune importance: which parameters and which pairs explain a train step's ATE and its
// failures (fANOVA on random-forest surrogates), and where that disagrees with Spearman.
#include <iostream>
#include <memory>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "method/step_importance.hpp"
#include "method/study_commands.hpp"

namespace studyfile = slamtune::studyfile;
namespace analysis = slamtune::analysis;

namespace {

const slamtune::cli::VerbRegistrar reg{
    48, "importance", [](CLI::App& app, int& exit_code) {
      struct Args {
        std::string file, step, storage;
        bool json = false;
      };
      auto args = std::make_shared<Args>();
      auto* sub = app.add_subcommand(
          "importance",
          "Which parameters and pairs of parameters explain a train step's ATE and its "
          "failures: fANOVA of random forests over the trials, fractions of the variance with "
          "their std over trees");
      sub->add_option("file", args->file, "study file (YAML)")->required();
      sub->add_option("--step", args->step, "train step (default: the first train step)");
      sub->add_option("--storage", args->storage, "storage URL (default: the file's storage:)");
      sub->add_flag("--json", args->json, "print one JSON object with every effect");
      sub->callback([args, &exit_code] {
        namespace method = slamtune::method;
        const auto file = studyfile::load_study_file(args->file);
        const auto results = method::load_study_results(file, args->storage);
        const auto importance = method::study_importance(file, results, args->step);
        const auto verdicts =
            analysis::importance_verdicts(importance, method::sensitivity_influences(results));
        if (args->json) {
          auto j = analysis::to_json(importance);
          j["against_spearman"] = verdicts;
          std::cout << j.dump(2) << "\n";
        } else {
          for (const auto& line : analysis::importance_lines(importance)) std::cout << line << "\n";
          if (!verdicts.empty()) std::cout << "against Spearman's one-at-a-time rho:\n";
          for (const auto& line : verdicts) std::cout << "  " << line << "\n";
        }
        exit_code = slamtune::kExitOk;
      });
    }};

}  // namespace
