// A target file or a settings template that ends in the middle of something (an unclosed flow
// list, an unterminated string) is rejected on its last line, a line the file has, not the one
// past it (found by the fuzz harnesses: tests/fuzz/corpus/{target_spec,settings}/regression-*).
#include <gtest/gtest.h>

#include <functional>

#include "core/input_error.hpp"
#include "target/settings_writer.hpp"
#include "target/target_spec.hpp"

namespace slamtune::target {
namespace {

std::size_t rejected_line(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.line();
  }
  ADD_FAILURE() << "accepted";
  return 0;
}

TEST(EndOfTextLines, AnUnclosedFlowListAtTheEndOfATargetFileIsOnItsLastLine) {
  EXPECT_EQ(rejected_line([] {
              parse_target_spec("kind: command\ncommand: [\"{executable}\"\n", "t.yaml", ".");
            }),
            2u);
}

TEST(EndOfTextLines, AnUnterminatedStringAtTheEndOfATemplateIsOnItsLastLine) {
  const Config values{{"a", ParamValue{1.0}}};
  EXPECT_EQ(rejected_line([&] {
              patch_settings("{\"a\": 1, \"b\n", SettingsFormat::json, values, "s.json");
            }),
            1u);
}

}  // namespace
}  // namespace slamtune::target
