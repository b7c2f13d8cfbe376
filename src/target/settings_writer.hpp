#pragma once
// Writes a config into a SLAM system's own settings file by patching a template: only the
// values of the tuned keys change; every other byte (comments, blank lines, spacing, key order,
// OpenCV quirks such as `Viewer.PointSize:2` or `!!opencv-matrix` blocks) stays as it was. A
// tuned key the template does not contain is an error by default: a typo in a parameter name
// must not turn into a silently ignored parameter.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "core/config.hpp"

namespace slamtune::target {

enum class SettingsFormat {
  opencv_yaml,  // OpenCV FileStorage YAML (`%YAML:1.0`): ORB-SLAM2, ORB-SLAM3, ...
  yaml,         // plain YAML; nested keys are addressed as a.b.c
  json,         // nested objects addressed as a.b.c (or a key containing dots)
  ini,          // [section] key = value; addressed as section.key
  key_value,    // key=value (or key = value) lines
};

std::string_view to_string(SettingsFormat format);
// "opencv-yaml", "yaml", "json", "ini", "key-value" (underscores accepted); InputError naming
// `source` otherwise.
SettingsFormat parse_settings_format(std::string_view text, const std::string& source);
// From the content (`%YAML:1.0` first line) and the file extension (.json .ini .yaml .yml).
SettingsFormat guess_settings_format(const std::filesystem::path& file, std::string_view content);

struct PatchOptions {
  bool add_missing_keys = false;  // append keys the template lacks instead of failing
};

// The template text with the values of `values` replaced. `source` names the template in errors
// (InputError with the line of a malformed entry, or the key that is missing).
std::string patch_settings(std::string_view template_text, SettingsFormat format,
                           const Config& values, const std::string& source,
                           const PatchOptions& options = {});

// A settings file with only `values`, for targets without a template (e.g. stvo's --params).
std::string write_settings(SettingsFormat format, const Config& values);

// How a value is spelled in a format (OpenCV YAML has no booleans: 1/0).
std::string format_value(SettingsFormat format, const ParamValue& value);

// Reads the file (InputError if unreadable).
std::string read_text_file(const std::filesystem::path& file);
// Writes atomically enough for our use: to a temporary beside it, then renamed.
void write_text_file(const std::filesystem::path& file, std::string_view text);

}  // namespace slamtune::target
