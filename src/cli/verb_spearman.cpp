// slamtune spearman: ranks parameters by |Spearman rho| between value and mean ATE, with sign,
// p-value and bootstrap CI, from (parameter, value, ATE) rows.
#include <fmt/format.h>

#include <iostream>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "method/score_output.hpp"
#include "method/score_tables.hpp"

namespace {

struct SpearmanOptions {
  std::string file;
  bool json = false;
  slamtune::analysis::SensitivityOptions analysis;
};

const slamtune::cli::VerbRegistrar reg{
    61, "spearman", [](CLI::App& app, int& exit_code) {
      auto options = std::make_shared<SpearmanOptions>();
      auto* sub = app.add_subcommand(
          "spearman",
          "Rank parameters by |Spearman rho| of value against mean ATE (sign, p-value, "
          "bootstrap CI) from parameter,value,ATE rows");
      sub->add_option("file", options->file, "CSV rows parameter,value,ATE (repeats averaged)")
          ->required();
      sub->add_flag("--json", options->json, "print JSON instead of a table");
      sub->add_option("--top", options->analysis.top_k, "mark only the top k as selected (0: all)");
      sub->add_option("--alpha", options->analysis.significance_level,
                      "significance level of the p-value")
          ->capture_default_str()
          ->check(CLI::Range(0.0, 1.0));
      sub->add_option("--resamples", options->analysis.bootstrap_resamples,
                      "bootstrap resamples of the CI")
          ->capture_default_str();
      sub->add_option("--seed", options->analysis.seed, "bootstrap seed")->capture_default_str();
      sub->callback([options, &exit_code] {
        const auto runs = slamtune::method::read_sweep(options->file);
        const auto influences = slamtune::analysis::analyse_sensitivity(runs, options->analysis);
        if (options->json) {
          std::cout << slamtune::method::sensitivity_json(influences).dump(2) << "\n";
        } else {
          std::cout << slamtune::method::sensitivity_text(influences);
        }
        exit_code = slamtune::kExitOk;
      });
    }};

}  // namespace
