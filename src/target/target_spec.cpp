#include "target/target_spec.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "core/input_error.hpp"
#include "core/input_lines.hpp"
#include "core/located_yaml.hpp"
#include "core/parse_number.hpp"
#include "target/process.hpp"
#include "target/target_file_schema.hpp"

namespace slamtune::target {
namespace {

std::size_t line_of(const YAML::Node& node) {
  return node.Mark().is_null() ? 0 : static_cast<std::size_t>(node.Mark().line) + 1;
}

struct Reader {
  std::string source;
  std::filesystem::path base_dir;

  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    throw InputError(source, line_of(node), message);
  }
  std::string scalar(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, "'" + key + "' must be a single value");
    return node.as<std::string>();
  }
  double number(const YAML::Node& node, const std::string& key) const {
    const auto value = parse_finite_double(scalar(node, key));
    if (!value) fail(node, "'" + key + "' must be a number, got '" + node.as<std::string>() + "'");
    return *value;
  }
  bool boolean(const YAML::Node& node, const std::string& key) const {
    const std::string text = scalar(node, key);
    if (text == "true" || text == "yes") return true;
    if (text == "false" || text == "no") return false;
    fail(node, "'" + key + "' must be true or false, got '" + text + "'");
  }
  // Relative to the target file's folder, made absolute now: the program runs in its own
  // workdir, where a relative path would name something else.
  std::filesystem::path path(const YAML::Node& node, const std::string& key) const {
    std::filesystem::path p = scalar(node, key);
    return p.is_absolute() ? p : std::filesystem::absolute(base_dir / p).lexically_normal();
  }
  std::vector<std::string> strings(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence())
      fail(node, "'" + key + "' must be a list, e.g. [\"{executable}\", \"--x\"]");
    std::vector<std::string> out;
    for (const auto& item : node) out.push_back(scalar(item, key));
    return out;
  }
};

// Placeholders a command template may use; {param:NAME} passes one parameter's value.
const std::set<std::string>& known_placeholders() {
  static const std::set<std::string> names{
      "executable", "config",      "sequence",   "output",        "seed",
      "workdir",    "first_frame", "last_frame", "end_frame",     "frames",
      "fidelity",   "vocabulary",  "stats",      "sequence_name", "rectify_alpha"};
  return names;
}

void check_template(const std::vector<std::string>& command, const std::string& source,
                    std::size_t line) {
  for (const std::string& arg : command) {
    for (std::size_t i = 0; i < arg.size(); ++i) {
      if (arg[i] == '{' && i + 1 < arg.size() && arg[i + 1] == '{') {
        ++i;
        continue;
      }
      if (arg[i] != '{') continue;
      const auto close = arg.find('}', i);
      if (close == std::string::npos)
        throw InputError(
            source, line,
            "unclosed '{' in command argument '" + arg + "' (write {{ for a literal brace)");
      const std::string name = arg.substr(i + 1, close - i - 1);
      if (!name.starts_with("param:") && !known_placeholders().count(name))
        throw InputError(source, line,
                         "unknown placeholder {" + name + "} in '" + arg +
                             "'; known: {config} {sequence} {output} {seed} {workdir} "
                             "{first_frame} {last_frame} {end_frame} {frames} {fidelity} "
                             "{executable} {vocabulary} {stats} {sequence_name} {rectify_alpha} "
                             "{param:NAME}");
      i = close;
    }
  }
}

std::string self_directory() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

}  // namespace

std::string_view to_string(TargetKind kind) {
  switch (kind) {
    case TargetKind::stvo:
      return "stvo";
    case TargetKind::command:
      return "command";
    case TargetKind::orbslam2:
      return "orbslam2";
  }
  return "unknown";
}

std::vector<std::string> preset_command(TargetKind kind) {
  switch (kind) {
    case TargetKind::stvo:
      return {"{executable}", "--sequence", "{sequence}", "--frames",  "{frames}", "--params",
              "{config}",     "--seed",     "{seed}",     "--threads", "1",        "--output",
              "{output}",     "--format",   "kitti",      "--stats",   "{stats}"};
    case TargetKind::orbslam2:
      // ORB-SLAM2's own example: stereo_kitti VOCABULARY SETTINGS SEQUENCE, run in the workdir
      // (it writes CameraTrajectory.txt there).
      return {"{executable}", "{vocabulary}", "{config}", "{sequence}"};
    case TargetKind::command:
      return {};
  }
  return {};
}

std::string default_stvo_executable() {
  const std::string dir = self_directory();
  if (!dir.empty() && ::access((dir + "/stvo").c_str(), X_OK) == 0) return dir + "/stvo";
  return "stvo";
}

std::chrono::milliseconds parse_duration(std::string_view text, const std::string& source,
                                         std::size_t line) {
  struct Unit {
    std::string_view suffix;
    double ms;
  };
  constexpr Unit units[] = {{"ms", 1.0}, {"s", 1e3}, {"m", 60e3}, {"min", 60e3}, {"h", 3600e3}};
  double factor = 1e3;
  std::string_view number = text;
  for (const auto& unit : units) {
    if (text.size() > unit.suffix.size() && text.ends_with(unit.suffix)) {
      const auto head = text.substr(0, text.size() - unit.suffix.size());
      if (parse_finite_double(head)) {
        factor = unit.ms;
        number = head;
        break;
      }
    }
  }
  const auto value = parse_finite_double(number);
  if (!value || *value < 0)
    throw InputError(source, line,
                     "'" + std::string(text) + "' is not a duration; write e.g. 120s, 500ms, 2m");
  // Beyond about 30,000 years a duration is a typo, and beyond 2^63 ms it has no value at all.
  if (*value * factor > 1e15)
    throw InputError(source, line, "'" + std::string(text) + "' is too long a duration");
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::llround(*value * factor)));
}

std::uintmax_t parse_byte_size(std::string_view text, const std::string& source, std::size_t line) {
  struct Unit {
    std::string_view suffix;
    double bytes;
  };
  constexpr Unit units[] = {{"KiB", 1024.0},     {"MiB", 1048576.0}, {"GiB", 1073741824.0},
                            {"kB", 1e3},         {"KB", 1e3},        {"MB", 1e6},
                            {"GB", 1e9},         {"K", 1024.0},      {"M", 1048576.0},
                            {"G", 1073741824.0}, {"B", 1.0}};
  double factor = 1.0;
  std::string_view number = text;
  for (const auto& unit : units) {
    if (text.size() > unit.suffix.size() && text.ends_with(unit.suffix)) {
      factor = unit.bytes;
      number = text.substr(0, text.size() - unit.suffix.size());
      break;
    }
  }
  while (!number.empty() && number.back() == ' ') number.remove_suffix(1);
  const auto value = parse_finite_double(number);
  if (!value || *value <= 0)
    throw InputError(source, line,
                     "'" + std::string(text) + "' is not a size; write e.g. 4GiB, 512MiB");
  // Converting a double beyond the integer's range is undefined (found by the target-file fuzz
  // harness under UBSan); no machine has an exbibyte to limit.
  if (*value * factor >= 0x1p60)
    throw InputError(source, line, "'" + std::string(text) + "' is too large a size");
  return static_cast<std::uintmax_t>(*value * factor);
}

ParameterListing import_parameter_listing(const std::string& executable,
                                          const std::vector<std::string>& args,
                                          const std::string& source) {
  char pattern[] = "/tmp/slamtune-params-XXXXXX";
  const char* dir = ::mkdtemp(pattern);
  if (dir == nullptr) throw std::runtime_error("cannot create a temporary folder");
  const std::filesystem::path workdir(dir);
  ProcessOptions options;
  options.argv.push_back(executable);
  options.argv.insert(options.argv.end(), args.begin(), args.end());
  options.workdir = workdir;
  options.stdout_file = workdir / "listing.json";
  options.stderr_file = workdir / "listing.stderr";
  options.timeout = std::chrono::seconds(30);
  const ProcessResult result = run_process(options);
  std::string text, error_tail;
  try {
    text = read_text_file(options.stdout_file);
  } catch (const InputError&) {
  }
  error_tail = tail_lines(options.stderr_file, 5);
  std::error_code ec;
  std::filesystem::remove_all(workdir, ec);
  if (result.termination != Termination::exited || result.exit_code != 0)
    throw InputError(source, 0,
                     "'" + executable + "' failed to print its parameters (" +
                         (result.start_error.empty() ? "exit " + std::to_string(result.exit_code)
                                                     : result.start_error) +
                         ")" + (error_tail.empty() ? "" : ": " + error_tail));
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(
        source, 0,
        "'" + executable + "' printed a parameter listing that is not JSON: " + e.what());
  }
  return parse_parameter_listing(json, source + " (listing of " + executable + ")");
}

namespace {

// The kind, the program, and what the kind implies (settings format, output, lost codes).
TargetSpec read_kind_and_program(const Reader& read, const YAML::Node& root,
                                 const std::string& source) {
  TargetSpec spec;
  spec.source = source;
  if (!root["kind"]) throw InputError(source, 1, "missing 'kind' (stvo, command or orbslam2)");
  const std::string kind = read.scalar(root["kind"], "kind");
  if (kind == "stvo")
    spec.kind = TargetKind::stvo;
  else if (kind == "command")
    spec.kind = TargetKind::command;
  else if (kind == "orbslam2")
    spec.kind = TargetKind::orbslam2;
  else
    read.fail(root["kind"], "unknown kind '" + kind + "'; use stvo, command or orbslam2");

  if (const auto node = root["executable"]) {
    // A path (it has a '/') is relative to this file; a bare name is a program on PATH.
    const std::string exe = read.scalar(node, "executable");
    spec.executable_line = line_of(node);
    spec.executable =
        exe.find('/') == std::string::npos ? exe : read.path(node, "executable").string();
  } else if (spec.kind == TargetKind::stvo) {
    spec.executable = default_stvo_executable();
  } else {
    throw InputError(source, 1, "missing 'executable' (the program to run)");
  }

  if (spec.kind == TargetKind::stvo) {
    spec.settings_format = SettingsFormat::yaml;
    spec.settings_file = "params.yaml";
    spec.lost_exit_codes = {3};
  } else if (spec.kind == TargetKind::orbslam2) {
    spec.settings_format = SettingsFormat::opencv_yaml;
    spec.settings_file = "settings.yaml";
    spec.output_file = "CameraTrajectory.txt";
  }

  return spec;
}

// The argv template and the settings file written for each run.
void read_command_and_settings(const Reader& read, const YAML::Node& root,
                               const std::string& source, TargetSpec& spec) {
  if (const auto node = root["command"]) {
    spec.command = read.strings(node, "command");
    if (spec.command.empty()) read.fail(node, "'command' must not be empty");
    check_template(spec.command, source, line_of(node));
  } else if (spec.kind == TargetKind::command) {
    throw InputError(source, 1,
                     "a command target needs 'command', the argv template, e.g. "
                     "[\"{executable}\", \"{config}\", \"{sequence}\", \"{output}\"]");
  }

  if (const auto node = root["settings"]) {
    if (!node.IsMap()) read.fail(node, "'settings' must be a mapping {template, format, file}");
    if (node["template"]) spec.settings_template = read.path(node["template"], "settings.template");
    if (node["file"]) spec.settings_file = read.scalar(node["file"], "settings.file");
    if (node["add_missing_keys"])
      spec.add_missing_keys = read.boolean(node["add_missing_keys"], "settings.add_missing_keys");
    if (node["format"]) {
      spec.settings_format =
          parse_settings_format(read.scalar(node["format"], "settings.format"),
                                source + ":" + std::to_string(line_of(node["format"])));
    } else if (spec.settings_template) {
      std::string head;
      try {
        head = read_text_file(*spec.settings_template).substr(0, 16);
      } catch (const InputError&) {
      }
      spec.settings_format = guess_settings_format(*spec.settings_template, head);
    }
    if (spec.settings_template && !std::filesystem::is_regular_file(*spec.settings_template))
      read.fail(node["template"],
                "settings template '" + spec.settings_template->string() + "' does not exist");
  }
  if (spec.kind == TargetKind::orbslam2 && !spec.settings_template)
    throw InputError(source, 1,
                     "an orbslam2 target needs settings: {template: KITTI04-12.yaml} (the "
                     "settings file of the camera; only tuned keys are changed)");
}

// Where the trajectory is, the vocabulary, and the limits and environment of a run.
void read_output_and_limits(const Reader& read, const YAML::Node& root, const std::string& source,
                            TargetSpec& spec) {
  if (const auto node = root["output"]) {
    if (!node.IsMap()) read.fail(node, "'output' must be a mapping {file, format}");
    if (node["file"]) spec.output_file = read.scalar(node["file"], "output.file");
    if (node["format"]) {
      const std::string format = read.scalar(node["format"], "output.format");
      if (format == "kitti")
        spec.output_format = traj::TrajectoryFormat::kitti;
      else if (format == "tum")
        spec.output_format = traj::TrajectoryFormat::tum;
      else
        read.fail(node["format"], "output.format must be kitti or tum, got '" + format + "'");
    }
  }
  if (const auto node = root["vocabulary"]) spec.vocabulary = read.path(node, "vocabulary");
  if (spec.kind == TargetKind::orbslam2 && !spec.vocabulary)
    throw InputError(source, 1, "an orbslam2 target needs 'vocabulary' (ORBvoc.txt)");

  if (const auto node = root["timeout"])
    spec.timeout = parse_duration(read.scalar(node, "timeout"), source, line_of(node));
  if (const auto node = root["kill_grace"])
    spec.kill_grace = parse_duration(read.scalar(node, "kill_grace"), source, line_of(node));
  if (const auto node = root["memory_limit"])
    spec.memory_limit_bytes =
        parse_byte_size(read.scalar(node, "memory_limit"), source, line_of(node));
  if (const auto node = root["output_cap"])
    spec.output_cap_bytes = parse_byte_size(read.scalar(node, "output_cap"), source, line_of(node));
  if (const auto node = root["min_tracked_fraction"]) {
    spec.min_tracked_fraction = read.number(node, "min_tracked_fraction");
    if (spec.min_tracked_fraction < 0 || spec.min_tracked_fraction > 1)
      read.fail(node, "min_tracked_fraction must be between 0 and 1");
  }
  if (const auto node = root["stderr_tail_lines"])
    spec.stderr_tail_lines = static_cast<std::size_t>(read.number(node, "stderr_tail_lines"));
  if (const auto node = root["environment"]) {
    if (!node.IsMap()) read.fail(node, "'environment' must be a mapping NAME: value");
    for (const auto& entry : node)
      spec.environment.emplace_back(entry.first.as<std::string>(),
                                    read.scalar(entry.second, "environment"));
  }
  if (const auto node = root["lost_exit_codes"]) {
    spec.lost_exit_codes.clear();
    for (const auto& item : node)
      spec.lost_exit_codes.push_back(static_cast<int>(read.number(item, "lost_exit_codes")));
  }
}

// The parameter listing: inline, from a JSON file, or printed by the program.
void read_parameter_listing(const Reader& read, const YAML::Node& root, const std::string& source,
                            TargetSpec& spec) {
  const int listing_sources = (root["parameters"] ? 1 : 0) + (root["parameters_file"] ? 1 : 0) +
                              (root["parameters_from"] ? 1 : 0);
  if (listing_sources > 1)
    throw InputError(source, 1, "give only one of parameters, parameters_file and parameters_from");
  if (const auto node = root["parameters"]) {
    // The YAML list has the shape of the JSON listing; convert through JSON.
    if (!node.IsSequence()) read.fail(node, "'parameters' must be a list of {name, type, default}");
    nlohmann::json entries = nlohmann::json::array();
    for (const auto& item : node) {
      if (!item.IsMap()) read.fail(item, "each parameter must be a mapping {name, type, default}");
      nlohmann::json entry = nlohmann::json::object();
      for (const auto& field : item) {
        const auto name = field.first.as<std::string>();
        if (field.second.IsSequence()) {
          entry[name] = nlohmann::json::array();
          for (const auto& v : field.second) entry[name].push_back(v.as<std::string>());
          continue;
        }
        const std::string text = read.scalar(field.second, name);
        if (name == "name" || name == "type" || name == "description") {
          entry[name] = text;
        } else if (const auto i = parse_int64(text)) {
          entry[name] = *i;
        } else if (const auto d = parse_finite_double(text)) {
          entry[name] = *d;
        } else if (text == "true" || text == "false") {
          entry[name] = text == "true";
        } else {
          entry[name] = text;
        }
      }
      entries.push_back(entry);
    }
    spec.parameters = parse_parameter_listing(nlohmann::json{{"parameters", entries}},
                                              source + ":" + std::to_string(line_of(node)));
  } else if (const auto file_node = root["parameters_file"]) {
    const auto file = read.path(file_node, "parameters_file");
    try {
      spec.parameters =
          parse_parameter_listing(nlohmann::json::parse(read_text_file(file)), file.string());
    } catch (const nlohmann::json::exception& e) {
      throw InputError(file.string(), 0,
                       std::string("is not a JSON parameter listing: ") + e.what());
    }
  } else if (const auto from = root["parameters_from"]) {
    const auto args = from.IsSequence() ? read.strings(from, "parameters_from")
                                        : std::vector<std::string>{"--print-params", "--json"};
    spec.parameters = import_parameter_listing(spec.executable, args,
                                               source + ":" + std::to_string(line_of(from)));
  }
}

// parse_target_spec without its last guard (below). The schema (target/target_file.schema.json)
// checks keys, types and ranges first; what is left are the checks only a target can make.
TargetSpec read_target_spec(const std::string& yaml_text, const std::string& source,
                            const std::filesystem::path& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, static_cast<std::size_t>(e.mark.line) + 1, e.msg);
  }
  if (!root.IsMap()) throw InputError(source, 1, "a target file must be a YAML mapping");
  target_file_schema().check(locate_yaml(root, source), source);
  const Reader read{source, base_dir};
  TargetSpec spec = read_kind_and_program(read, root, source);
  read_command_and_settings(read, root, source, spec);
  read_output_and_limits(read, root, source, spec);
  read_parameter_listing(read, root, source, spec);
  return spec;
}

}  // namespace

TargetSpec parse_target_spec(const std::string& yaml_text, const std::string& source,
                             const std::filesystem::path& base_dir) {
  try {
    return read_target_spec(yaml_text, source, base_dir);
  } catch (const YAML::Exception& e) {
    // A node of another kind than the reader asked for, wherever it is: its line, not a crash.
    throw within_lines(InputError(source, static_cast<std::size_t>(e.mark.line + 1),
                                  "cannot read this value as a single name or number: is a list "
                                  "or mapping where one value belongs, or a ':' missing? (" +
                                      e.msg + ")"),
                       source, yaml_text);
  } catch (const InputError& e) {
    // A mark at the end of the text (an empty value, an unclosed flow) is on its last line.
    throw within_lines(e, source, yaml_text);
  }
}

TargetSpec load_target_spec(const std::filesystem::path& file) {
  const std::string text = read_text_file(file);
  return parse_target_spec(text, file.string(), file.parent_path());
}

}  // namespace slamtune::target
