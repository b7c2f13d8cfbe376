#include <signal.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "core/input_error.hpp"
#include "dataset/asl_sequence.hpp"
#include "target/orbslam2_euroc.hpp"
#include "target/pose_frames.hpp"
#include "target/target.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::target {
namespace {

std::string frame_name(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu.png", index);
  return name;
}

// ORB-SLAM2's stereo_kitti runs over a whole folder. A frame range becomes a folder of its own
// in the workdir: times.txt with the range's lines and image_0/, image_1/ of symlinks numbered
// from 000000, so the program sees a shortened sequence without any image being copied.
std::filesystem::path make_sequence_view(const SequenceRef& sequence,
                                         const std::filesystem::path& workdir) {
  const auto view = workdir / "sequence";
  std::filesystem::remove_all(view);
  std::filesystem::create_directories(view / "image_0");
  std::filesystem::create_directories(view / "image_1");
  std::ifstream times_in(sequence.path / "times.txt");
  if (!times_in)
    throw InputError((sequence.path / "times.txt").string(), 0,
                     "is missing; a frame range for an orbslam2 target needs the KITTI odometry "
                     "layout (times.txt, image_0/, image_1/)");
  std::ofstream times_out(view / "times.txt");
  std::string line;
  for (std::size_t index = 0; std::getline(times_in, line) && index < sequence.end_frame; ++index)
    if (index >= sequence.first_frame) times_out << line << '\n';
  for (std::size_t i = 0; i < sequence.frame_count(); ++i) {
    const auto source_name = frame_name(sequence.first_frame + i);
    for (const char* camera : {"image_0", "image_1"})
      std::filesystem::create_symlink(
          std::filesystem::absolute(sequence.path / camera / source_name),
          view / camera / frame_name(i));
  }
  // Calibration, if present, travels along (ORB-SLAM2 reads its own settings, others may not).
  if (std::filesystem::exists(sequence.path / "calib.txt"))
    std::filesystem::create_symlink(std::filesystem::absolute(sequence.path / "calib.txt"),
                                    view / "calib.txt");
  return view;
}

std::string describe_limit(std::uintmax_t bytes) {
  return std::to_string(bytes / (1024 * 1024)) + " MiB";
}

bool mentions_out_of_memory(const std::string& text) {
  for (const char* phrase : {"bad_alloc", "Cannot allocate memory", "out of memory",
                             "Out of memory", "std::length_error", "memory exhausted"})
    if (text.find(phrase) != std::string::npos) return true;
  return false;
}

class ProcessTarget final : public Target {
 public:
  explicit ProcessTarget(TargetSpec spec) : spec_(std::move(spec)) {
    if (spec_.command.empty()) spec_.command = preset_command(spec_.kind);
    if (spec_.settings_template) template_text_ = read_text_file(*spec_.settings_template);
    const auto names = command_parameters(spec_.command);
    argv_parameters_.insert(names.begin(), names.end());
    uses_config_file_ = std::any_of(spec_.command.begin(), spec_.command.end(), [](const auto& a) {
      return a.find("{config}") != std::string::npos;
    });
  }

  const TargetSpec& spec() const override { return spec_; }

  std::string settings_text(const Config& values) const override {
    return spec_.settings_template ? patch_settings(template_text_, spec_.settings_format, values,
                                                    spec_.settings_template->string(),
                                                    PatchOptions{spec_.add_missing_keys})
                                   : write_settings(spec_.settings_format, values);
  }

  RunResult run(const Config& config, const SequenceRef& sequence,
                const RunOptions& options) const override {
    RunResult result;
    result.workdir = std::filesystem::absolute(options.workdir);
    std::filesystem::create_directories(result.workdir);
    result.stdout_log = result.workdir / "stdout.log";
    result.stderr_log = result.workdir / "stderr.log";
    result.trajectory_file = result.workdir / spec_.output_file;
    result.frames_expected = sequence.frame_count();
    // A previous attempt of this run (interrupted, or killed with the tuner) may have left its
    // files: never read a stale trajectory as this attempt's result.
    std::error_code ec;
    std::filesystem::remove(result.trajectory_file, ec);
    const auto stats_file = result.workdir / "stats.json";
    std::filesystem::remove(stats_file, ec);

    // Parameters passed as arguments stay out of the settings file; the rest go into it.
    Config file_values;
    for (const auto& [key, value] : config)
      if (!argv_parameters_.count(key)) file_values[key] = value;
    const auto settings_path = result.workdir / spec_.settings_file;
    if (!uses_config_file_ && !file_values.empty())
      throw InputError(spec_.source.string(), 0,
                       "parameter '" + file_values.begin()->first +
                           "' cannot reach the target: its command has neither {config} nor "
                           "{param:" +
                           file_values.begin()->first + "}");
    // ORB-SLAM2 on an ASL sequence is stereo_euroc: the calibration of its settings comes from
    // the sequence's sensor.yaml files, its images and stamps from a view of the range.
    std::optional<dataset::StereoSequence> asl;
    if (spec_.kind == TargetKind::orbslam2 && dataset::is_asl_folder(sequence.path))
      asl = dataset::open_stereo_sequence(
          sequence.path, dataset::FrameRangeSpec{sequence.first_frame, sequence.end_frame},
          sequence.open_options);
    if (uses_config_file_)
      write_text_file(settings_path, asl ? orbslam2_euroc_settings(settings_text(file_values), *asl)
                                         : settings_text(file_values));

    std::filesystem::path sequence_path = sequence.path;
    std::vector<std::string> command = spec_.command;
    if (asl) {
      const auto view = make_euroc_view(*asl, result.workdir);
      if (command == preset_command(TargetKind::orbslam2))
        command = {"{executable}",     "{vocabulary}",      "{config}",
                   view.left.string(), view.right.string(), view.times.string()};
    } else if (spec_.kind == TargetKind::orbslam2 && !sequence.is_whole()) {
      sequence_path = make_sequence_view(sequence, result.workdir);
    }
    // stvo opens an ASL sequence itself: it rectifies as the study's sequence says.
    if (spec_.kind == TargetKind::stvo && command == preset_command(TargetKind::stvo) &&
        dataset::is_asl_folder(sequence.path))
      command.insert(command.end(), {"--rectify-alpha", "{rectify_alpha}"});

    CommandContext context;
    context.executable = spec_.executable;
    context.config = settings_path.string();
    context.sequence = std::filesystem::absolute(sequence_path).string();
    context.output = result.trajectory_file.string();
    context.workdir = result.workdir.string();
    context.vocabulary = spec_.vocabulary ? spec_.vocabulary->string() : std::string();
    context.stats = stats_file.string();
    context.sequence_name = sequence.name;
    context.seed = options.seed;
    context.fidelity = options.fidelity;
    context.rectify_alpha = sequence.open_options.rectify_alpha;
    // orbslam2 sees a view that starts at 0; the others get the range in file indices.
    const bool viewed = sequence_path != sequence.path;
    context.first_frame = viewed ? 0 : sequence.first_frame;
    context.end_frame = viewed ? sequence.frame_count() : sequence.end_frame;
    // A {param:NAME} takes the config's value, else the target listing's default: a settings
    // file falls back on its template the same way.
    const Config argv_values = with_defaults(config);
    context.parameters = &argv_values;

    ProcessOptions process;
    process.argv = expand_command(command, context, spec_.source.string());
    process.workdir = result.workdir;
    process.stdout_file = result.stdout_log;
    process.stderr_file = result.stderr_log;
    process.output_cap_bytes = spec_.output_cap_bytes;
    process.timeout = spec_.timeout;
    process.kill_grace = spec_.kill_grace;
    process.memory_limit_bytes = spec_.memory_limit_bytes;
    process.environment = spec_.environment;
    process.cancel = options.cancel;
    result.process = run_process(process);
    classify(result, sequence);
    if (std::filesystem::exists(stats_file)) {
      try {
        result.target_stats = nlohmann::json::parse(read_text_file(stats_file));
      } catch (const std::exception&) {
        result.target_stats = nullptr;  // a broken stats file does not change the outcome
      }
    }
    apply_reported_tracking(result);
    return result;
  }

 private:
  void classify(RunResult& result, const SequenceRef& sequence) const {
    const ProcessResult& p = result.process;
    if (p.termination == Termination::exited) result.exit_code = p.exit_code;
    if (p.signal != 0) result.signal = p.signal;
    auto keep_stderr = [&] {
      result.stderr_tail = tail_lines(result.stderr_log, spec_.stderr_tail_lines);
    };
    switch (p.termination) {
      case Termination::cancelled:
        result.outcome = Outcome::interrupted;
        result.cause = "stopped by the user";
        return;
      case Termination::timed_out:
        keep_stderr();
        result.outcome = Outcome::timeout;
        result.cause = "still running after " +
                       std::to_string(std::chrono::duration<double>(spec_.timeout).count()) +
                       " s; process group killed";
        return;
      case Termination::failed_to_start:
        result.outcome = Outcome::crashed;
        result.cause = "did not start: " + p.start_error;
        return;
      case Termination::signaled:
        keep_stderr();
        result.outcome = Outcome::crashed;
        result.cause = "killed by " + signal_name(p.signal);
        add_memory_hint(result);
        return;
      case Termination::exited:
        break;
    }
    const bool lost = std::find(spec_.lost_exit_codes.begin(), spec_.lost_exit_codes.end(),
                                p.exit_code) != spec_.lost_exit_codes.end();
    if (p.exit_code != 0 && !lost) {
      keep_stderr();
      result.outcome = Outcome::crashed;
      result.cause = "exited with status " + std::to_string(p.exit_code);
      add_memory_hint(result);
      return;
    }
    read_estimate(result, sequence);
    if (lost && result.outcome == Outcome::ok) {
      result.outcome = Outcome::incomplete;
      result.cause =
          "the target reported lost tracking (exit status " + std::to_string(p.exit_code) + ")";
    }
    if (result.outcome != Outcome::ok) keep_stderr();
  }

  // stvo writes a (predicted) pose for every frame, also for frames it failed to track, and
  // says in its stats how many it really tracked: that count decides `incomplete`.
  void apply_reported_tracking(RunResult& result) const {
    if (result.outcome != Outcome::ok || !result.target_stats.is_object()) return;
    const auto it = result.target_stats.find("tracked_frames");
    if (it == result.target_stats.end() || !it->is_number_unsigned()) return;
    const auto tracked = std::min(result.frames_tracked, it->get<std::size_t>());
    result.frames_tracked = tracked;
    const double fraction =
        result.frames_expected == 0
            ? 0.0
            : static_cast<double>(tracked) / static_cast<double>(result.frames_expected);
    if (fraction + 1e-12 < spec_.min_tracked_fraction) {
      result.outcome = Outcome::incomplete;
      result.cause = "the target reports " + std::to_string(tracked) + " of " +
                     std::to_string(result.frames_expected) +
                     " frames tracked (the others predicted); minimum fraction " +
                     std::to_string(spec_.min_tracked_fraction);
      result.stderr_tail = tail_lines(result.stderr_log, spec_.stderr_tail_lines);
    }
  }

  void add_memory_hint(RunResult& result) const {
    if (!spec_.memory_limit_bytes) return;
    const bool near_limit = static_cast<double>(result.process.peak_rss_kb) * 1024.0 >=
                            0.9 * static_cast<double>(*spec_.memory_limit_bytes);
    if (near_limit || mentions_out_of_memory(result.stderr_tail))
      result.cause +=
          " after exceeding the memory limit of " + describe_limit(*spec_.memory_limit_bytes);
  }

  void read_estimate(RunResult& result, const SequenceRef& sequence) const {
    std::error_code ec;
    const auto size = std::filesystem::file_size(result.trajectory_file, ec);
    if (ec || size == 0) {
      result.outcome = Outcome::no_trajectory;
      result.cause = ec ? "wrote no trajectory file '" + spec_.output_file + "'"
                        : "wrote an empty trajectory file";
      return;
    }
    traj::Trajectory estimate;
    try {
      estimate = read_run_estimate(result.trajectory_file, spec_.output_format);
    } catch (const InputError& e) {
      result.outcome = Outcome::invalid_trajectory;
      result.cause = e.what();
      return;
    } catch (const std::exception& e) {
      result.outcome = Outcome::invalid_trajectory;
      result.cause = std::string("unreadable trajectory: ") + e.what();
      return;
    }
    if (estimate.empty()) {
      result.outcome = Outcome::no_trajectory;
      result.cause = "the trajectory file holds no poses";
      return;
    }
    const std::size_t expected = sequence.frame_count();
    auto paired = frames_of_poses(estimate, sequence);
    if (const auto* why = std::get_if<std::string>(&paired)) {
      result.outcome = Outcome::invalid_trajectory;
      result.cause = *why;
      return;
    }
    auto frame_of = std::get<std::vector<std::size_t>>(std::move(paired));
    // ORB-SLAM2 writes the rectified left camera's poses; ASL ground truth is the body's.
    if (spec_.kind == TargetKind::orbslam2 && sequence.body_from_camera)
      traj::camera_to_body_frame_in_place(estimate, *sequence.body_from_camera);
    result.frames_tracked = frame_of.size();
    result.trajectory = std::move(estimate);
    result.frame_of = std::move(frame_of);
    const double fraction =
        expected == 0 ? 0.0
                      : static_cast<double>(result.frames_tracked) / static_cast<double>(expected);
    if (fraction + 1e-12 < spec_.min_tracked_fraction) {
      result.outcome = Outcome::incomplete;
      result.cause = "tracked " + std::to_string(result.frames_tracked) + " of " +
                     std::to_string(expected) + " frames (minimum fraction " +
                     std::to_string(spec_.min_tracked_fraction) + ")";
      return;
    }
    result.outcome = Outcome::ok;
  }

  TargetSpec spec_;
  std::string template_text_;
  std::set<std::string> argv_parameters_;
  bool uses_config_file_ = false;
};

}  // namespace

Config Target::with_defaults(const Config& config) const {
  Config full = config;
  if (spec().parameters)
    for (const auto& info : spec().parameters->parameters)
      if (!full.count(info.name)) full[info.name] = info.default_value;
  return full;
}

std::unique_ptr<Target> make_target(TargetSpec spec) {
  return std::make_unique<ProcessTarget>(std::move(spec));
}

std::vector<std::string> command_parameters(const std::vector<std::string>& command) {
  std::vector<std::string> names;
  for (const std::string& arg : command) {
    for (auto pos = arg.find("{param:"); pos != std::string::npos;
         pos = arg.find("{param:", pos + 1)) {
      const auto close = arg.find('}', pos);
      if (close != std::string::npos) names.push_back(arg.substr(pos + 7, close - pos - 7));
    }
  }
  return names;
}

bool passes_rectify_alpha(const TargetSpec& spec) {
  if (spec.kind == TargetKind::orbslam2) return true;
  if (spec.kind == TargetKind::stvo &&
      (spec.command.empty() || spec.command == preset_command(TargetKind::stvo)))
    return true;
  return std::any_of(spec.command.begin(), spec.command.end(), [](const std::string& arg) {
    return arg.find("{rectify_alpha}") != std::string::npos;
  });
}

std::vector<std::string> expand_command(const std::vector<std::string>& command,
                                        const CommandContext& context, const std::string& source) {
  auto lookup = [&](const std::string& name) -> std::string {
    if (name == "executable") return context.executable;
    if (name == "config") return context.config;
    if (name == "sequence") return context.sequence;
    if (name == "sequence_name") return context.sequence_name;
    if (name == "output") return context.output;
    if (name == "workdir") return context.workdir;
    if (name == "vocabulary") return context.vocabulary;
    if (name == "stats") return context.stats;
    if (name == "seed") return std::to_string(context.seed);
    if (name == "fidelity") return slamtune::to_string(ParamValue{context.fidelity});
    if (name == "rectify_alpha") return slamtune::to_string(ParamValue{context.rectify_alpha});
    if (name == "first_frame") return std::to_string(context.first_frame);
    if (name == "last_frame")
      return std::to_string(context.end_frame == 0 ? 0 : context.end_frame - 1);
    if (name == "end_frame") return std::to_string(context.end_frame);
    if (name == "frames")
      return std::to_string(context.first_frame) + ":" + std::to_string(context.end_frame);
    if (name.starts_with("param:")) {
      const std::string key = name.substr(6);
      if (context.parameters) {
        const auto it = context.parameters->find(key);
        if (it != context.parameters->end()) return slamtune::to_string(it->second);
      }
      throw InputError(source, 0,
                       "the command passes {param:" + key + "} but the config has no value for '" +
                           key + "'; set it (--set " + key + "=...) or give it a default");
    }
    throw InputError(source, 0, "unknown placeholder {" + name + "}");
  };
  std::vector<std::string> argv;
  argv.reserve(command.size());
  for (const std::string& arg : command) {
    std::string out;
    for (std::size_t i = 0; i < arg.size(); ++i) {
      const char c = arg[i];
      if ((c == '{' || c == '}') && i + 1 < arg.size() && arg[i + 1] == c) {
        out += c;
        ++i;
        continue;
      }
      if (c != '{') {
        out += c;
        continue;
      }
      const auto close = arg.find('}', i);
      if (close == std::string::npos)
        throw InputError(source, 0, "unclosed '{' in command argument '" + arg + "'");
      out += lookup(arg.substr(i + 1, close - i - 1));
      i = close;
    }
    argv.push_back(std::move(out));
  }
  return argv;
}

}  // namespace slamtune::target
