// stvo: the embedded stereo visual SLAM of slamtune, run by the tuner as a black box.
//   stvo --sequence DIR [--frames A:B] [--params F.yaml] [--set k=v]... [--seed N] [--threads N]
//        [--rectify-alpha A] --output TRAJ [--format kitti|tum] [--stats STATS.json]
// An ASL sequence (EuRoC, TUM-VI: a folder with mav0/) is rectified on the fly and its
// trajectory written in the body (IMU) frame, like its ground truth; TUM stamps are then the
// data.csv nanoseconds as exact decimal seconds.
//   stvo --print-params [--json]
// Exit codes: 0 ok; 2 bad input or parameters; 3 tracking lost beyond recovery (the partial
// trajectory is still written).
#include <sys/resource.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/option_errors.hpp"
#include "core/input_error.hpp"
#include "dataset/stereo_sequence.hpp"
#include "traj/trajectory_io.hpp"
#include "vo/parameters.hpp"
#include "vo/run_sequence.hpp"

namespace {

constexpr int kExitLost = 3;

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports kilobytes
}

int run(int argc, char** argv) {
  CLI::App app{"stvo - stereo visual SLAM whose every constant is a named parameter"};
  std::string sequence_dir, frames, params_file, output, format = "kitti", stats_file;
  std::vector<std::string> assignments;
  std::uint64_t seed = 0;
  int threads = 1;
  slamtune::dataset::SequenceOptions sequence_options;
  bool print_params = false, json = false, quiet = false;
  app.add_option(
      "--sequence", sequence_dir,
      "stereo sequence folder (KITTI odometry or raw layout, or ASL: a folder with mav0/)");
  app.add_option("--frames", frames, "frames A:B (A..B-1), A: or :B");
  app.add_option("--rectify-alpha", sequence_options.rectify_alpha,
                 "ASL sequences: how much of the distorted images rectification keeps, 0 (only "
                 "pixels both cameras see) to 1 (every pixel)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--params", params_file, "flat YAML file 'key: value' of parameter overrides")
      ->check(CLI::ExistingFile);
  app.add_option("--set", assignments, "parameter override key=value (repeatable, after --params)");
  app.add_option("--seed", seed, "seed of the RANSAC sampling");
  app.add_option("--threads", threads, "threads for OpenCV and Ceres (1: bit-identical runs)")
      ->check(CLI::Range(1, 256));
  app.add_option("--output", output, "trajectory file to write (one pose per frame)");
  app.add_option("--format", format, "trajectory format")->check(CLI::IsMember({"kitti", "tum"}));
  app.add_option("--stats", stats_file, "JSON file with failed frames, map counts, time per stage");
  app.add_flag("--print-params", print_params, "list every parameter with default, range, meaning");
  app.add_flag("--json", json, "with --print-params: machine-readable JSON");
  app.add_flag("--quiet", quiet, "no progress summary on stderr");
  slamtune::cli::refuse_negative_unsigned_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return slamtune::cli::report_parse_error(app, e, "stvo");
  }

  if (print_params) {
    if (json)
      std::cout << slamtune::vo::parameters_json().dump(2) << "\n";
    else
      std::cout << slamtune::vo::parameters_text();
    return 0;
  }
  if (sequence_dir.empty() || output.empty()) {
    std::cerr << "stvo: error: --sequence and --output are required (or --print-params)\n";
    return slamtune::kExitBadInput;
  }

  slamtune::vo::Settings settings;
  if (!params_file.empty()) slamtune::vo::apply_yaml_file(settings, params_file);
  for (const auto& a : assignments) slamtune::vo::apply_assignment(settings, a);
  slamtune::vo::validate_settings(settings);

  const auto sequence = slamtune::dataset::open_stereo_sequence(
      sequence_dir, slamtune::dataset::parse_frame_range(frames, "--frames"), sequence_options);
  if (!quiet && (!sequence.left_only_stamps.empty() || !sequence.right_only_stamps.empty()))
    std::cerr << fmt::format(
        "stvo: warning: {} left and {} right images have no partner of the same stamp and are "
        "left out (first: {})\n",
        sequence.left_only_stamps.size(), sequence.right_only_stamps.size(),
        sequence.left_only_stamps.empty() ? sequence.right_only_stamps.front()
                                          : sequence.left_only_stamps.front());
  auto run = slamtune::vo::run_sequence(sequence, settings, seed, threads);
  if (sequence.body_from_camera)
    slamtune::traj::camera_to_body_frame_in_place(run.trajectory, *sequence.body_from_camera);

  if (format == "tum" && !sequence.stamps_ns.empty()) {
    const std::vector<std::int64_t> stamps(
        sequence.stamps_ns.begin(),
        sequence.stamps_ns.begin() + static_cast<std::ptrdiff_t>(run.trajectory.size()));
    slamtune::traj::write_tum_nanoseconds(run.trajectory, stamps, output);
  } else if (format == "tum") {
    slamtune::traj::write_tum(run.trajectory, output);
  } else {
    slamtune::traj::write_kitti(run.trajectory, output);
  }

  const auto& stats = run.stats;
  if (!stats_file.empty()) {
    auto j = slamtune::vo::to_json(stats);
    j["sequence"] = sequence.path.string();
    j["frame_range"] = slamtune::dataset::to_string(sequence.range);
    j["layout"] = slamtune::dataset::to_string(sequence.layout);
    const auto& c = sequence.calibration;  // rectified, for ASL sequences
    j["calibration"] = {{"fx", c.fx},
                        {"fy", c.fy},
                        {"cx", c.cx},
                        {"cy", c.cy},
                        {"baseline", c.baseline},
                        {"width", c.width},
                        {"height", c.height}};
    if (sequence.body_from_camera) j["pose_frame"] = "body";
    j["seed"] = seed;
    j["threads"] = threads;
    j["peak_rss_mb"] = peak_rss_mb();
    j["poses_written"] = run.trajectory.size();
    std::ofstream out(stats_file);
    if (!out) throw slamtune::InputError(stats_file, 0, "cannot write the stats file");
    out << j.dump(2) << "\n";
  }
  if (!quiet)
    std::cerr << fmt::format(
        "stvo: {} frames, {} failed, {} keyframes ({} in map), {} map points, {:.1f} ms/frame, "
        "peak {:.0f} MB\n",
        stats.frames, stats.failed_frames.size(), stats.keyframes_created, stats.keyframes_in_map,
        stats.points_in_map,
        1000.0 * stats.total_seconds() /
            static_cast<double>(std::max<std::size_t>(stats.frames, 1)),
        peak_rss_mb());
  if (run.lost_beyond_recovery) {
    std::cerr << fmt::format(
        "stvo: tracking lost beyond recovery at frame {} (more than {} "
        "untracked frames in a row); partial trajectory written\n",
        stats.frames - 1, settings.max_lost_frames);
    return kExitLost;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const slamtune::InputError& e) {
    std::cerr << "stvo: error: " << e.what() << "\n";
    return slamtune::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "stvo: error: " << e.what() << "\n";
    return 1;
  }
}
