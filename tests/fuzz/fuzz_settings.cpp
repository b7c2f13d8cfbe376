// A SLAM system's settings template patched with a config (ORB-SLAM2's OpenCV YAML, plain YAML,
// JSON, INI, key=value; the format guessed from the content as a target file's template is).
// What must hold: accepted or rejected with InputError naming a line of the template, and
// patching is idempotent: the patched text patched again with the same values is unchanged.
#include <cstdint>

#include "fuzz_support.hpp"
#include "target/settings_writer.hpp"

namespace {

using namespace slamtune;
using namespace slamtune::target;

const Config& values() {
  static const Config config = {{"ORBextractor.nFeatures", ParamValue{std::int64_t{2000}}},
                                {"Camera.fx", ParamValue{718.856}},
                                {"a", ParamValue{std::string("on")}},
                                {"section.key", ParamValue{0.5}}};
  return config;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto text = fuzz::as_text(data, size);
  const std::string source = (fuzz::scratch_dir() / "settings.template").string();
  for (const auto format : {SettingsFormat::opencv_yaml, SettingsFormat::yaml, SettingsFormat::json,
                            SettingsFormat::ini, SettingsFormat::key_value}) {
    for (const bool add : {false, true}) {
      try {
        const auto once = patch_settings(text, format, values(), source, {add});
        const auto twice = patch_settings(once, format, values(), source, {add});
        if (twice != once)
          fuzz::violated("patching " + std::string(to_string(format)) + " is not idempotent");
      } catch (const InputError& e) {
        fuzz::check_rejection(e, source, text);
      }
    }
  }
  return 0;
}
