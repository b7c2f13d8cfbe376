#pragma once
// A SLAM system as a black box: (config, sequence, seed) -> trajectory and outcome. Each run is
// a child process in its own workdir; the config reaches it through a settings file written for
// the run (patched from a template) and/or as {param:NAME} arguments, never through a shell.
//
// Adapters are presets of one process target: `stvo` (the embedded SLAM, params file + stats),
// `command` (any argv template) and `orbslam2` (stereo_kitti VOCABULARY SETTINGS SEQUENCE, run in
// the workdir, reading CameraTrajectory.txt; a frame range becomes a sequence view of symlinks).

#include <memory>

#include "core/config.hpp"
#include "target/run_types.hpp"
#include "target/target_spec.hpp"

namespace slamtune::target {

class Target {
 public:
  virtual ~Target() = default;
  virtual const TargetSpec& spec() const = 0;
  // Runs once. Every way the target can fail is an outcome in the result; exceptions are only
  // for unusable input (InputError: a config key the target has no way to receive, a broken
  // template) and failures of the tuner's own machine (cannot create the workdir).
  virtual RunResult run(const Config& config, const SequenceRef& sequence,
                        const RunOptions& options) const = 0;
  // The settings file of `values` in the target's own format: its template patched (an
  // ORB-SLAM2 settings file), or written fresh (an stvo parameter file). What a run gets for the
  // parameters that do not travel as {param:NAME}, and what `recommend --write` writes.
  virtual std::string settings_text(const Config& values) const = 0;
  // The config with the target's defaults filled in for keys it lists but `config` lacks.
  Config with_defaults(const Config& config) const;
};

std::unique_ptr<Target> make_target(TargetSpec spec);

// Placeholder values of one run, for expanding a command template.
struct CommandContext {
  std::string executable, config, sequence, output, workdir, vocabulary, stats, sequence_name;
  std::uint64_t seed = 0;
  double fidelity = 1.0;
  std::size_t first_frame = 0, end_frame = 0;
  double rectify_alpha = 0.0;  // the sequence's (ASL; SequenceRef::open_options)
  const Config* parameters = nullptr;
};
// Expands {name} and {param:NAME} inside each argument (an argument never splits in two);
// "{{" and "}}" are literal braces. InputError for an unknown name or parameter.
std::vector<std::string> expand_command(const std::vector<std::string>& command,
                                        const CommandContext& context, const std::string& source);
// The parameters a template passes as {param:NAME}.
std::vector<std::string> command_parameters(const std::vector<std::string>& command);
// Whether the target's program learns an ASL sequence's rectify_alpha: stvo's preset command
// passes --rectify-alpha, the orbslam2 target writes the rectification into the settings, and
// any other command must pass {rectify_alpha} itself, or the program rectifies with its own.
bool passes_rectify_alpha(const TargetSpec& spec);

}  // namespace slamtune::target
