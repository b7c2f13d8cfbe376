#include "exec/study_setup.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "core/input_error.hpp"
#include "core/input_lines.hpp"
#include "core/parameter_listing.hpp"
#include "core/random.hpp"
#include "dataset/frame_range.hpp"
#include "dataset/stereo_sequence.hpp"
#include "studyfile/study_sequence.hpp"
#include "target/process.hpp"
#include "target/settings_writer.hpp"
#include "target/startable_program.hpp"

#include <stdlib.h>
#include <nlohmann/json.hpp>

namespace slamtune::exec {

namespace {

std::size_t line_of(const YAML::Node& node) {
  return node.Mark().line >= 0 ? static_cast<std::size_t>(node.Mark().line) + 1 : 0;
}

target::TargetSpec load_target(const studyfile::StudyFile& file) {
  YAML::Emitter out;
  out << file.target;
  try {
    return target::parse_target_spec(out.c_str(), file.target_source, file.target_base_dir);
  } catch (const InputError& e) {
    // The spec was re-emitted from the study file, so its line numbers are not the file's;
    // name the target key's line instead.
    if (file.target_source == file.path.string()) {
      throw InputError(file.path.string(), line_of(file.target),
                       fmt::format("target: {}", e.what()));
    }
    throw;
  }
}

// stvo's listing: asked once, so that "a tuned parameter the target does not have" is an error
// before any run. Bounds that are not numbers (stvo writes false/true for a bool's, null for a
// categorical's) say nothing the type does not, and the listing parser only takes numbers.
ParameterListing stvo_listing(const std::string& executable) {
  char pattern[] = "/tmp/slamtune-stvo-params-XXXXXX";
  const char* dir = ::mkdtemp(pattern);
  if (dir == nullptr) throw std::runtime_error("cannot create a temporary folder");
  const std::filesystem::path workdir(dir);
  target::ProcessOptions options;
  options.argv = {executable, "--print-params", "--json"};
  options.workdir = workdir;
  options.stdout_file = workdir / "listing.json";
  options.stderr_file = workdir / "listing.stderr";
  options.timeout = std::chrono::seconds(30);
  const auto result = target::run_process(options);
  std::string text;
  if (std::filesystem::exists(options.stdout_file))
    text = target::read_text_file(options.stdout_file);
  const std::string tail = target::tail_lines(options.stderr_file, 5);
  std::error_code ec;
  std::filesystem::remove_all(workdir, ec);
  const std::string source = executable + " --print-params --json";
  if (result.termination != target::Termination::exited || result.exit_code != 0) {
    throw InputError(
        source, 0,
        fmt::format("stvo failed to list its parameters ({}){}{}",
                    result.start_error.empty() ? fmt::format("exit {}", result.exit_code)
                                               : result.start_error,
                    tail.empty() ? "" : ": ", tail));
  }
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 0, std::string("not a JSON parameter listing: ") + e.what());
  }
  return parse_parameter_listing(json, source);
}

}  // namespace

PreparedStudy prepare_study(const studyfile::StudyFile& file, const PathMap& paths) {
  PreparedStudy prepared;
  auto spec = load_target(file);
  if (!paths.empty()) {
    if (spec.executable.find('/') != std::string::npos)
      spec.executable = paths.apply(spec.executable).string();
    if (spec.settings_template) spec.settings_template = paths.apply(*spec.settings_template);
    if (spec.vocabulary) spec.vocabulary = paths.apply(*spec.vocabulary);
  }
  if (!spec.parameters && spec.kind == target::TargetKind::stvo) {
    // stvo lists its own parameters; asking it once makes "a tuned parameter the target does
    // not have" an error before any run.
    spec.parameters = stvo_listing(spec.executable);
  }
  const ParameterListing* listing = spec.parameters ? &*spec.parameters : nullptr;
  if (file.space.IsMap()) {
    try {
      prepared.setup.space = search_space_from_yaml(file.space, file.path.string(), listing);
    } catch (const InputError& e) {
      // An empty value at the end of the file is marked past its last line: name the last.
      throw within_lines_of_its_file(e);
    }
  }

  for (std::size_t i = 0; i < file.steps.size(); ++i) {
    const auto* sensitivity = std::get_if<studyfile::SensitivityStep>(&file.steps[i]);
    if (!sensitivity) continue;
    for (const auto& name : sensitivity->parameters) {
      if (!prepared.setup.space.find(name)) {
        throw InputError(file.path.string(), file.step_lines[i],
                         fmt::format("sensitivity parameter '{}' is not in 'space:'", name));
      }
    }
    const auto& placebo = sensitivity->placebo;
    if (!placebo.empty() && !prepared.setup.space.find(placebo)) {
      if (!listing || !listing->find(placebo)) {
        throw InputError(file.path.string(), file.step_lines[i],
                         fmt::format("placebo '{}' is not a parameter of the target{}", placebo,
                                     listing ? "" : " (it lists none: put it in 'space:')"));
      }
      const auto space = search_space_from_listing(*listing, {placebo}, file.path.string());
      prepared.setup.placebo = space.parameters().front();
    }
  }
  // (The optimiser each train step names is checked by the pipeline before its first run.)
  for (std::size_t i = 0; i < file.steps.size(); ++i) {
    const auto* train = std::get_if<studyfile::TrainStep>(&file.steps[i]);
    if (!train) continue;
    for (const auto& name : train->parameters) {
      if (!prepared.setup.space.find(name)) {
        throw InputError(file.path.string(), file.step_lines[i],
                         fmt::format("train parameter '{}' is not in 'space:'", name));
      }
    }
  }

  // Every sequence a step uses is opened now; each needs ground truth (every step scores ATE).
  std::vector<std::string> used;
  for (const auto& step : file.steps) {
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, studyfile::SensitivityStep>) {
            used.push_back(s.sequence);
          } else if constexpr (!std::is_same_v<T, studyfile::SelectStep>) {
            used.insert(used.end(), s.sequences.begin(), s.sequences.end());
          }
        },
        step);
  }
  for (const auto& entry : file.sequences) {
    if (std::find(used.begin(), used.end(), entry.name) == used.end()) continue;
    const auto range =
        dataset::parse_frame_range(entry.frames, "sequences." + entry.name + ".frames");
    // The entry's options (rectify_alpha, ground_truth) travel in the ref to every run, here
    // and on a worker, which prepares the study from the same file.
    auto ref =
        studyfile::open_study_sequence(entry, paths.apply(entry.path), range, file.path.string());
    if (!ref.ground_truth) {
      throw InputError(file.path.string(), entry.line,
                       fmt::format("sequence '{}' ({}) has no ground truth (poses.txt beside the "
                                   "images or ../poses/NN.txt): ATE cannot be scored",
                                   entry.name, entry.path.string()));
    }
    if (entry.rectify_alpha_line != 0 && !target::passes_rectify_alpha(spec)) {
      throw InputError(file.path.string(), entry.rectify_alpha_line,
                       fmt::format("sequence '{}': rectify_alpha cannot reach the target: its "
                                   "command passes no {{rectify_alpha}} (add it, as stvo's "
                                   "--rectify-alpha {{rectify_alpha}}, or remove the key)",
                                   entry.name));
    }
    prepared.setup.sequences[entry.name] = {entry.name, paths.apply(entry.path), ref.first_frame,
                                            ref.end_frame, ref.total_frames};
    prepared.sequences.emplace(entry.name, std::move(ref));
  }
  prepared.target_spec = spec;
  prepared.target = target::make_target(std::move(spec));
  return prepared;
}

void require_startable_target(const studyfile::StudyFile& file, const PreparedStudy& prepared) {
  if (file.target_source != file.path.string()) {
    target::require_startable_program(prepared.target_spec, file.target_source,
                                      prepared.target_spec.executable_line);
    return;
  }
  // An inline target was re-emitted for parsing: name the study file's own line.
  const auto executable = file.target["executable"];
  target::require_startable_program(prepared.target_spec, file.path.string(),
                                    line_of(executable ? executable : file.target));
}

exec::RunContext resolve_run(const PreparedStudy& prepared, const storage::RunRecord& run,
                             const storage::TrialRecord& trial) {
  const auto it = prepared.sequences.find(run.spec.sequence);
  if (it == prepared.sequences.end()) {
    throw InputError(
        fmt::format("run {} names sequence '{}', which the study file no longer "
                    "defines",
                    run.id, run.spec.sequence));
  }
  exec::RunContext context;
  context.target = prepared.target.get();
  context.sequence = it->second;
  // A multi-fidelity run uses a prefix of the range.
  const auto first = static_cast<std::size_t>(run.spec.first_frame);
  const auto end = static_cast<std::size_t>(run.spec.end_frame);
  if (first != context.sequence.first_frame || end != context.sequence.end_frame) {
    const std::size_t offset = first - context.sequence.first_frame;
    if (!context.sequence.times.empty()) {
      context.sequence.times = std::vector<double>(
          context.sequence.times.begin() + static_cast<std::ptrdiff_t>(offset),
          context.sequence.times.begin() + static_cast<std::ptrdiff_t>(offset + end - first));
    }
    context.sequence.first_frame = first;
    context.sequence.end_frame = end;
  }
  context.config = trial.config;
  return context;
}

std::filesystem::path default_work_root(const studyfile::StudyFile& file) {
  return std::filesystem::absolute(file.path).parent_path() / (file.name + "-runs");
}

ProcessRunExecutor::ProcessRunExecutor(storage::Storage& storage, const PreparedStudy& prepared,
                                       exec::ExecutorOptions options)
    : storage_(storage), prepared_(prepared), options_(std::move(options)) {}

bool ProcessRunExecutor::execute(storage::StudyId study, const std::string& step) {
  auto options = options_;
  options.step = step;
  exec::Executor executor(storage_, options);
  const auto report = executor.drain(
      study, [this](const storage::RunRecord& run, const storage::TrialRecord& trial) {
        return resolve_run(prepared_, run, trial);
      });
  return !report.cancelled;
}

}  // namespace slamtune::exec
