// slamtune rates: scores candidate configs against the default's CIs (thesis 4.1.2), from
// numbers obtained anywhere, through the code path that scores a study's test step.
#include <fmt/format.h>

#include <iostream>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "method/score_output.hpp"
#include "method/score_tables.hpp"

namespace {

struct RatesOptions {
  std::string default_csv;
  std::string candidates_csv;
  bool json = false;
  bool z = false;
};

const slamtune::cli::VerbRegistrar reg{
    60, "rates", [](CLI::App& app, int& exit_code) {
      auto options = std::make_shared<RatesOptions>();
      auto* sub = app.add_subcommand(
          "rates",
          "Optimality/proximity/under-performance/success/failure rates of candidate configs "
          "against the default's confidence intervals, and the error-reduction table");
      sub->add_option("--default", options->default_csv,
                      "CSV: sequence,lower,upper or sequence,mean,std,n")
          ->required();
      sub->add_option("--candidates", options->candidates_csv,
                      "CSV: header config,<sequence>...; cells ATE, 0/empty = failed, or "
                      "mean/lower/upper")
          ->required();
      sub->add_flag("--json", options->json, "print JSON instead of tables");
      sub->add_flag("--z", options->z, "default CI from mean,std,n with z = 1.96, not Student t");
      sub->callback([options, &exit_code] {
        const auto references = slamtune::method::read_default_intervals(
            options->default_csv,
            options->z ? slamtune::IntervalKind::normal_z : slamtune::IntervalKind::student_t);
        const auto scores =
            slamtune::method::read_and_score_candidates(options->candidates_csv, references);
        if (options->json) {
          std::cout << slamtune::method::rates_json(scores, references).dump(2) << "\n";
        } else {
          std::cout << slamtune::method::rates_text(scores, references);
        }
        exit_code = slamtune::kExitOk;
      });
    }};

}  // namespace
