// slamtune drift: KITTI odometry devkit drift (t_err %, r_err deg/100 m) overall and per length.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/traj_common.hpp"
#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "traj/kitti_drift.hpp"

namespace {

void add_drift(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<slamtune::cli::TrajPairOptions>();
  CLI::App* sub = app.add_subcommand(
      "drift",
      "KITTI odometry devkit drift of EST against REF: segments of 100..800 m (measured on "
      "REF) starting every 10 frames; poses matched by index.");
  slamtune::cli::add_pair_arguments(sub, *options);
  sub->add_flag("--json", options->json, "print one JSON object instead of the table");
  sub->callback([options, &exit_code] {
    namespace traj = slamtune::traj;
    const auto pair = slamtune::cli::read_pair(*options, /*rotations=*/true);
    const traj::DriftResult result = traj::evaluate_kitti_drift(pair.ref, pair.est);
    if (options->json) {
      std::cout << traj::to_json(result).dump(2) << "\n";
    } else {
      std::cout << fmt::format("KITTI drift over {} segments\n", result.segments);
      std::cout << fmt::format("  {:>8} {:>9} {:>10} {:>16}\n", "length", "segments", "t_err %",
                               "r_err deg/100m");
      for (const auto& p : result.per_length) {
        std::cout << fmt::format("  {:>6.0f} m {:>9} {:>10.4f} {:>16.4f}\n", p.length, p.segments,
                                 p.t_err_percent, p.r_err_deg_per_100m);
      }
      std::cout << fmt::format("  {:>8} {:>9} {:>10.4f} {:>16.4f}\n", "all", result.segments,
                               result.t_err_percent, result.r_err_deg_per_100m);
    }
    exit_code = slamtune::kExitOk;
  });
}

const slamtune::cli::VerbRegistrar registrar{12, "drift", add_drift};

}  // namespace
