// slamtune rpe: relative pose error over pose pairs a delta apart, agreeing with evo_rpe.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/top_view_figure.hpp"
#include "cli/traj_common.hpp"
#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "traj/rpe.hpp"

namespace {

struct RpeCliOptions {
  slamtune::cli::TrajPairOptions pair;
  double delta = 1.0;
  std::string unit = "frames";
  bool all_pairs = false;
};

void add_rpe(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<RpeCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "rpe",
      "Relative pose error of EST against REF over pose pairs DELTA frames or metres apart "
      "(pairs chosen on the estimate, as evo_rpe).");
  slamtune::cli::add_pair_arguments(sub, options->pair);
  sub->add_option("--delta", options->delta, "distance between the poses of a pair")
      ->capture_default_str();
  sub->add_option("--unit", options->unit, "frames or meters")->capture_default_str();
  sub->add_flag("--all-pairs", options->all_pairs,
                "every pose starts a pair (default: consecutive, non-overlapping pairs)");
  slamtune::cli::add_evaluation_options(sub, options->pair);
  sub->callback([options, &exit_code] {
    namespace traj = slamtune::traj;
    const auto& o = options->pair;
    slamtune::cli::check_plot_file(o.plot);
    traj::RpeOptions rpe;
    rpe.delta = options->delta;
    rpe.unit = traj::parse_delta_unit(options->unit, "--unit");
    rpe.all_pairs = options->all_pairs;
    rpe.relation = traj::parse_pose_relation(o.relation, "--relation");
    rpe.alignment = traj::parse_alignment(o.align, "--align");
    rpe.n_to_align = o.n_to_align;
    rpe.association = slamtune::cli::association_options(o);
    rpe.keep_errors = !o.plot.empty();
    const auto pair = slamtune::cli::read_pair(o, /*rotations=*/true);
    const traj::RpeResult result = traj::evaluate_rpe(pair.ref, pair.est, rpe);
    const bool angle = rpe.relation == traj::PoseRelation::angle_deg;
    if (o.json) {
      std::cout << traj::to_json(result, rpe).dump(2) << "\n";
    } else {
      std::cout << slamtune::cli::statistics_table(
          fmt::format("RPE w.r.t. {} for delta = {} ({}), {} pairs",
                      angle ? "rotation angle (deg)" : "translation part (m)", rpe.delta,
                      traj::to_string(rpe.unit), rpe.all_pairs ? "all" : "consecutive"),
          result.n, result.stats, result.alignment, angle ? "deg" : "m");
    }
    if (!o.plot.empty()) {
      // Each pair's error drawn at its second pose.
      std::vector<Eigen::Vector3d> reference, estimate;
      for (std::size_t k = 0; k < result.association.count; ++k)
        reference.push_back(pair.ref.positions[result.association.ref_index(k)]);
      for (const auto& [i, j] : result.pairs) {
        (void)i;
        estimate.push_back(
            result.alignment.apply(pair.est.positions[result.association.est_index(j)]));
      }
      slamtune::cli::write_top_view_figure(
          o.plot, reference, estimate, result.errors,
          {.title = fmt::format("RPE, delta {} {}, rmse {:.4f} {}", rpe.delta,
                                traj::to_string(rpe.unit), result.stats.rmse, angle ? "deg" : "m"),
           .error_label = angle ? "RPE [deg]" : "RPE [m]"});
    }
    exit_code = slamtune::kExitOk;
  });
}

const slamtune::cli::VerbRegistrar registrar{11, "rpe", add_rpe};

}  // namespace
