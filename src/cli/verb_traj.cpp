// slamtune traj: trajectory file utilities (info, convert, generate), like a small evo_traj.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/traj_common.hpp"
#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#include "traj/trajectory_generator.hpp"

namespace {

namespace traj = slamtune::traj;

struct TrajCliOptions {
  std::string file, format = "auto", times;
  bool json = false;
  // convert
  std::string input, output, to = "tum", times_out;
  // generate
  std::string ref_out, est_out, out_format = "tum";
  std::size_t poses = 1000;
  std::uint64_t seed = 1;
};

traj::Trajectory read_one(const std::string& file, const std::string& format,
                          const std::string& times) {
  traj::ReadOptions options;
  options.format = traj::parse_format(format, "--format");
  if (!times.empty()) options.times = times;
  return traj::read_trajectory(file, options);
}

void write_as(const traj::Trajectory& t, const std::string& file, const std::string& format) {
  const traj::TrajectoryFormat f = traj::parse_format(format, "--to");
  if (f == traj::TrajectoryFormat::kitti)
    traj::write_kitti(t, file);
  else if (f == traj::TrajectoryFormat::tum)
    traj::write_tum(t, file);
  else
    throw slamtune::InputError("--to", 0, "slamtune writes kitti or tum");
}

void add_traj(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<TrajCliOptions>();
  CLI::App* sub = app.add_subcommand("traj", "Trajectory files: info, convert, generate.");
  sub->require_subcommand(1);

  CLI::App* info = sub->add_subcommand("info", "Pose count, duration, path length and extent");
  info->add_option("FILE", o->file, "trajectory file")->required();
  info->add_option("--format", o->format, "auto, kitti, tum or euroc")->capture_default_str();
  info->add_option("--times", o->times, "KITTI: file of timestamps, one per pose");
  info->add_flag("--json", o->json, "print one JSON object");
  info->callback([o, &exit_code] {
    const traj::TrajectoryFormat format =
        o->format == "auto" ? traj::detect_format(o->file) : traj::parse_format(o->format);
    const traj::Trajectory t = read_one(o->file, o->format, o->times);
    Eigen::Vector3d lo = t.positions[0], hi = t.positions[0];
    for (const auto& p : t.positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    nlohmann::ordered_json j{{"file", o->file},
                             {"format", std::string(traj::to_string(format))},
                             {"poses", t.size()},
                             {"path_length_m", t.path_length()},
                             {"extent_m", {hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z()}}};
    if (t.has_stamps()) {
      j["t_start_s"] = t.stamps.front();
      j["t_end_s"] = t.stamps.back();
      j["duration_s"] = t.stamps.back() - t.stamps.front();
    }
    if (o->json) {
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << fmt::format(
          "{}: {} poses ({}), path {:.3f} m, extent {:.1f} x {:.1f} x {:.1f} m", o->file, t.size(),
          traj::to_string(format), t.path_length(), hi.x() - lo.x(), hi.y() - lo.y(),
          hi.z() - lo.z());
      if (t.has_stamps())
        std::cout << fmt::format(", {:.3f} s from {:.6f}", t.stamps.back() - t.stamps.front(),
                                 t.stamps.front());
      std::cout << "\n";
    }
    exit_code = slamtune::kExitOk;
  });

  CLI::App* convert = sub->add_subcommand("convert", "Rewrite a trajectory as KITTI or TUM");
  convert->add_option("IN", o->input, "input trajectory")->required();
  convert->add_option("OUT", o->output, "output file")->required();
  convert->add_option("--to", o->to, "kitti or tum")->capture_default_str();
  convert->add_option("--format", o->format, "input format: auto, kitti, tum or euroc")
      ->capture_default_str();
  convert->add_option("--times", o->times, "KITTI input: file of timestamps, one per pose");
  convert->add_option("--times-out", o->times_out, "KITTI output: also write the stamps here");
  convert->callback([o, &exit_code] {
    const traj::Trajectory t = read_one(o->input, o->format, o->times);
    // TUM lines start with a time stamp; a KITTI file has none, and inventing 0, 1, 2 s would
    // make a file that associates wrongly with any real one.
    if (!t.has_stamps() && traj::parse_format(o->to, "--to") == traj::TrajectoryFormat::tum)
      throw slamtune::InputError(
          o->input, 0,
          "has no time stamps (KITTI poses), and TUM needs one per pose: give the sequence's "
          "stamps with --times FILE (its times.txt)");
    write_as(t, o->output, o->to);
    if (!o->times_out.empty()) traj::write_times(t, o->times_out);
    exit_code = slamtune::kExitOk;
  });

  CLI::App* generate = sub->add_subcommand(
      "generate",
      "Write a synthetic ground truth and an estimate of it (scale error, offset, drift, noise)");
  generate->add_option("REF_OUT", o->ref_out, "ground-truth file to write")->required();
  generate->add_option("EST_OUT", o->est_out, "estimate file to write")->required();
  generate->add_option("--poses", o->poses, "number of poses")->capture_default_str();
  generate->add_option("--seed", o->seed, "random seed")->capture_default_str();
  generate->add_option("--to", o->out_format, "kitti or tum")->capture_default_str();
  generate->callback([o, &exit_code] {
    if (o->poses < 3) throw slamtune::InputError("--poses", 0, "give at least 3 poses");
    traj::GeneratorOptions g;
    g.poses = o->poses;
    g.seed = o->seed;
    const traj::TrajectoryPair pair = traj::generate_trajectory_pair(g);
    write_as(pair.reference, o->ref_out, o->out_format);
    write_as(pair.estimate, o->est_out, o->out_format);
    exit_code = slamtune::kExitOk;
  });
}

const slamtune::cli::VerbRegistrar registrar{13, "traj", add_traj};

}  // namespace
