// slamtune ape: absolute pose error of an estimate against a reference, agreeing with evo_ape.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/top_view_figure.hpp"
#include "cli/traj_common.hpp"
#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"

namespace {

void add_ape(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<slamtune::cli::TrajPairOptions>();
  CLI::App* sub = app.add_subcommand(
      "ape",
      "Absolute pose error (ATE) of EST against REF: associate, align (Umeyama), statistics of "
      "the per-pose error. Agrees with evo_ape.");
  slamtune::cli::add_pair_arguments(sub, *options);
  slamtune::cli::add_evaluation_options(sub, *options);
  sub->callback([options, &exit_code] {
    namespace traj = slamtune::traj;
    const auto& o = *options;
    slamtune::cli::check_plot_file(o.plot);
    traj::ApeOptions ape;
    ape.alignment = traj::parse_alignment(o.align, "--align");
    ape.n_to_align = o.n_to_align;
    ape.relation = traj::parse_pose_relation(o.relation, "--relation");
    ape.association = slamtune::cli::association_options(o);
    ape.keep_errors = !o.plot.empty();
    // Rotations matter for the angle and for origin alignment; translation APE needs none.
    const bool rotations = ape.relation == traj::PoseRelation::angle_deg ||
                           ape.alignment == traj::AlignmentType::origin;
    const auto pair = slamtune::cli::read_pair(o, rotations);
    const traj::ApeResult result = traj::evaluate_ape(pair.ref, pair.est, ape);
    const bool angle = ape.relation == traj::PoseRelation::angle_deg;
    if (o.json) {
      std::cout << traj::to_json(result).dump(2) << "\n";
    } else {
      std::cout << slamtune::cli::statistics_table(
          angle ? "APE w.r.t. rotation angle (deg)" : "APE w.r.t. translation part (m)", result.n,
          result.stats, result.alignment, angle ? "deg" : "m");
    }
    if (!o.plot.empty()) {
      std::vector<Eigen::Vector3d> reference(result.n), estimate(result.n);
      for (std::size_t k = 0; k < result.n; ++k) {
        reference[k] = pair.ref.positions[result.association.ref_index(k)];
        estimate[k] = result.alignment.apply(pair.est.positions[result.association.est_index(k)]);
      }
      slamtune::cli::write_top_view_figure(
          o.plot, reference, estimate, result.errors,
          {.title = fmt::format("APE, {} alignment, rmse {:.4f} {}",
                                traj::to_string(result.alignment.type), result.stats.rmse,
                                angle ? "deg" : "m"),
           .error_label = angle ? "APE [deg]" : "APE [m]"});
    }
    exit_code = slamtune::kExitOk;
  });
}

const slamtune::cli::VerbRegistrar registrar{10, "ape", add_ape};

}  // namespace
