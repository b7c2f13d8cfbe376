// Accuracy, speed and memory of stvo on a sequence with ground truth (CPU time, one thread):
//   stvo_accuracy --sequence DIR [--frames A:B] [--seed N] [--repeats R] [--set k=v]...
//                 [--sweep NAME=v1,v2,...]   (--help)
// For each configuration (defaults plus --set, or each value of the swept parameter) and seed it
// prints: frames, failed frames, keyframes, path length, SE(3)-aligned ATE RMSE (m and % of the
// path), KITTI-devkit t_err (%) and r_err (deg/100 m) when the path is long enough, CPU ms per
// frame without image decoding (and with it), frames per second, and the peak resident memory.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_cli.hpp"
#include "core/input_error.hpp"
#include "dataset/stereo_sequence.hpp"
#include "traj/ape.hpp"
#include "traj/kitti_drift.hpp"
#include "traj/trajectory_io.hpp"
#include "vo/parameters.hpp"
#include "vo/run_sequence.hpp"

using namespace slamtune;

namespace {

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

void report(const std::string& label, const traj::Trajectory* truth, const vo::SequenceRun& run) {
  const auto& s = run.stats;
  const double load = s.seconds[static_cast<std::size_t>(vo::Stage::load)];
  const double total = s.total_seconds();
  const double frames = static_cast<double>(std::max<std::size_t>(s.frames, 1));
  std::printf("%-34s frames %5zu failed %3zu kf %4zu", label.c_str(), s.frames,
              s.failed_frames.size(), s.keyframes_created);
  if (truth && run.trajectory.size() == truth->size()) {
    traj::ApeOptions o;
    o.alignment = traj::AlignmentType::se3;
    o.association.force_index = true;
    const double length = truth->path_length();
    const double ate = traj::evaluate_ape(*truth, run.trajectory, o).stats.rmse;
    std::printf("  path %7.1f m  ATE %7.3f m = %6.3f %%", length, ate, 100.0 * ate / length);
    if (length > 120.0) {
      const auto drift = traj::evaluate_kitti_drift(*truth, run.trajectory);
      std::printf("  t_err %6.3f %%  r_err %6.3f deg/100m", drift.t_err_percent,
                  drift.r_err_deg_per_100m);
    }
  }
  std::printf("  CPU %5.1f ms/frame (%5.1f with decoding) = %5.1f fps  peak %4.0f MB%s\n",
              1000.0 * (total - load) / frames, 1000.0 * total / frames, frames / (total - load),
              peak_rss_mb(), run.lost_beyond_recovery ? "  LOST" : "");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Accuracy, speed and memory of stvo on a sequence with ground truth (CPU time, one "
      "thread), for the defaults plus --set, or for each value of the swept parameter.",
      "stvo_accuracy"};
  std::string sequence_dir, frames, sweep;
  std::vector<std::string> sets;
  std::uint64_t seed = 1;
  int repeats = 1;
  app.add_option("--sequence", sequence_dir,
                 "stereo sequence folder (KITTI odometry or raw layout)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--frames", frames, "frames A:B (A..B-1), A: or :B; default: all");
  app.add_option("--seed", seed, "seed of the first run; repeat r uses seed + r")
      ->capture_default_str()
      ->check(bench::at_least(std::uint64_t{0}));
  app.add_option("--repeats", repeats, "runs per configuration, with consecutive seeds")
      ->capture_default_str()
      ->check(bench::at_least(1));
  app.add_option("--set", sets, "parameter override key=value (repeatable)");
  app.add_option("--sweep", sweep,
                 "run each value of one parameter in turn: NAME=v1,v2,... (on top of --set)");
  CLI11_PARSE(app, argc, argv);
  try {
    const auto seq =
        dataset::open_stereo_sequence(sequence_dir, dataset::parse_frame_range(frames));
    std::optional<traj::Trajectory> truth;
    if (seq.ground_truth) {
      const auto all = traj::read_trajectory(*seq.ground_truth, traj::TrajectoryFormat::kitti);
      truth = all.slice(seq.range.begin, seq.frame_count());
      // Express the truth relative to the first used frame, as stvo does.
      const Eigen::Isometry3d first_inverse = truth->pose(0).inverse();
      traj::transform_in_place(*truth, first_inverse);
    }
    std::printf("sequence %s (%s), frames %s, %dx%d\n", seq.path.c_str(),
                to_string(seq.layout).c_str(), dataset::to_string(seq.range).c_str(),
                seq.calibration.width, seq.calibration.height);
    vo::Settings base;
    for (const auto& s : sets) vo::apply_assignment(base, s);
    std::vector<std::pair<std::string, vo::Settings>> configs;
    if (sweep.empty()) {
      configs.emplace_back("defaults" + std::string(sets.empty() ? "" : "+set"), base);
    } else {
      const auto eq = sweep.find('=');
      if (eq == std::string::npos) throw InputError("--sweep", 0, "expected NAME=v1,v2,...");
      const std::string name = sweep.substr(0, eq);
      std::string rest = sweep.substr(eq + 1);
      while (!rest.empty()) {
        const auto comma = rest.find(',');
        const std::string value = rest.substr(0, comma);
        vo::Settings s = base;
        vo::set_parameter(s, name, value, "--sweep");
        configs.emplace_back(name + "=" + value, s);
        rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
      }
    }
    for (const auto& [label, settings] : configs) {
      vo::validate_settings(settings);
      for (int r = 0; r < repeats; ++r) {
        const auto run = vo::run_sequence(seq, settings, seed + static_cast<std::uint64_t>(r), 1);
        report(label + " seed " + std::to_string(seed + static_cast<std::uint64_t>(r)),
               truth ? &*truth : nullptr, run);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stvo_accuracy: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
