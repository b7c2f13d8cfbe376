#include "core/parse_number.hpp"

#include <gtest/gtest.h>

#include "core/input_error.hpp"

namespace slamtune {
namespace {

TEST(ParseNumber, AcceptsWholeNumbersOnly) {
  EXPECT_DOUBLE_EQ(*parse_double("1.5e-3"), 1.5e-3);
  EXPECT_DOUBLE_EQ(*parse_double("+2"), 2.0);
  EXPECT_DOUBLE_EQ(*parse_double("-0.25"), -0.25);
  EXPECT_FALSE(parse_double("1.5x"));
  EXPECT_FALSE(parse_double("abc"));
  EXPECT_FALSE(parse_double(""));
  EXPECT_FALSE(parse_double("+"));
}

TEST(ParseNumber, FiniteRejectsNanAndInf) {
  EXPECT_TRUE(parse_double("nan"));
  EXPECT_FALSE(parse_finite_double("nan"));
  EXPECT_FALSE(parse_finite_double("inf"));
  EXPECT_FALSE(parse_finite_double("-inf"));
  EXPECT_DOUBLE_EQ(*parse_finite_double("3"), 3.0);
}

TEST(ParseNumber, Integers) {
  EXPECT_EQ(*parse_int64("42"), 42);
  EXPECT_EQ(*parse_int64("-7"), -7);
  EXPECT_FALSE(parse_int64("4.2"));
}

TEST(InputError, NamesFileAndLine) {
  const InputError e("poses.txt", 12, "expected 12 numbers, found 11");
  EXPECT_STREQ(e.what(), "poses.txt:12: expected 12 numbers, found 11");
  EXPECT_EQ(e.line(), 12u);
  const InputError no_line("study.yaml", 0, "empty file");
  EXPECT_STREQ(no_line.what(), "study.yaml: empty file");
}

}  // namespace
}  // namespace slamtune
