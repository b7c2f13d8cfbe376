// A study file that ends in the middle of a flow list is rejected on its last line, a line the
// file has, not the one past it (found by the fuzz harness:
// tests/fuzz/corpus/study_file/regression-flow-unclosed-at-end*.yaml).
#include <gtest/gtest.h>

#include "core/input_error.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::studyfile {
namespace {

TEST(StudyFileEndLines, AnUnclosedFlowListAtTheEndIsOnTheLastLine) {
  try {
    parse_study_file("study: s\nsequences: [a\n", "s.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "s.yaml");
    EXPECT_EQ(e.line(), 2u) << e.what();
  }
}

}  // namespace
}  // namespace slamtune::studyfile
