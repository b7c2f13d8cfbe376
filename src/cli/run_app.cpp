#include "cli/run_app.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>
#include <exception>
#include <iostream>

#include "cli/option_errors.hpp"
#include "cli/verb_registry.hpp"
#include "cli/version.hpp"
#include "core/input_error.hpp"

namespace slamtune::cli {

void forget_launcher_tunables() {
  // glibc read the tunables when this process started; the environment only matters for
  // children from here on.
  if (std::getenv(kTunablesSetByLauncher) == nullptr) return;
  unsetenv("GLIBC_TUNABLES");
  unsetenv(kTunablesSetByLauncher);
}

int run_app(int argc, char** argv) {
  CLI::App app{
      "slamtune - tunes SLAM and visual-odometry parameters against ground truth.\n"
      "Trajectory evaluation agrees with evo; studies are stored, resumable and parallel."};
  app.set_version_flag("--version", std::string("slamtune ") + kVersion);
  app.require_subcommand(1);
  app.fallthrough(false);

  auto verbs = verb_registry();
  std::sort(verbs.begin(), verbs.end(),
            [](const auto& a, const auto& b) { return a.order < b.order; });
  int exit_code = kExitOk;
  for (const auto& verb : verbs) verb.add(app, exit_code);
  refuse_negative_unsigned_options(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 uses 0 for --help/--version and its own codes for usage errors; usage errors are
    // bad input, which every slamtune program reports with exit code 2.
    return report_parse_error(app, e, "slamtune");
  } catch (const InputError& e) {
    std::cerr << "slamtune: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "slamtune: error: " << e.what() << "\n";
    return kExitFailure;
  }
  return exit_code;
}

}  // namespace slamtune::cli
