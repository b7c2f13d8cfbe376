#include "method/score_tables.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/input_error.hpp"

namespace slamtune::method {
namespace {

const std::string kData = SLAMTUNE_METHOD_TEST_DATA;

std::string write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "slamtune_method_test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

void expect_input_error_at(const std::function<void()>& call, const std::string& path,
                           std::size_t line, const std::string& fragment) {
  try {
    call();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(e.line(), line);
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(DefaultTable, MeanStdNRowsUseStudentTOrZ) {
  const auto path = write_temp("summary.csv", "sequence,mean,std,n\nA,1.0,0.5,100\n");
  const auto t = read_default_intervals(path);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0].upper - t[0].mean, 1.9842169516 * 0.5 / 10.0, 1e-9);
  const auto z = read_default_intervals(path, IntervalKind::normal_z);
  EXPECT_NEAR(z[0].upper - z[0].mean, 1.959963985 * 0.5 / 10.0, 1e-9);
  // Without a header, four columns mean the same layout.
  const auto bare = write_temp("bare.csv", "A,1.0,0.5,100\n");
  EXPECT_DOUBLE_EQ(read_default_intervals(bare)[0].upper, t[0].upper);
}

TEST(DefaultTable, BadCellsNameFileAndLine) {
  const auto path = write_temp("bad_default.csv", "sequence,lower,upper\nA,0.1,0.2\nB,x,0.3\n");
  expect_input_error_at([&] { read_default_intervals(path); }, path, 3, "'x'");
  const auto swapped = write_temp("swapped.csv", "sequence,lower,upper\nA,0.3,0.2\n");
  expect_input_error_at([&] { read_default_intervals(swapped); }, swapped, 2, "above");
  const auto unknown = write_temp("unknown.csv", "sequence,low,upper\nA,0.1,0.2\n");
  expect_input_error_at([&] { read_default_intervals(unknown); }, unknown, 1, "'low'");
  expect_input_error_at([&] { read_default_intervals("/nonexistent/d.csv"); }, "/nonexistent/d.csv",
                        0, "cannot open");
}

// A run count too large for an integer is refused before it is converted (the conversion was
// undefined; found by the score-tables fuzz harness under UBSan).
TEST(DefaultTable, ARunCountBeyondAnIntegerIsRefused) {
  const auto huge = write_temp("huge_n.csv", "sequence,mean,std,n\nA,0.5,0.1,3.3e19\n");
  expect_input_error_at([&] { read_default_intervals(huge); }, huge, 2, "positive whole number");
  const auto fraction = write_temp("fraction_n.csv", "sequence,mean,std,n\nA,0.5,0.1,2.5\n");
  expect_input_error_at([&] { read_default_intervals(fraction); }, fraction, 2, "whole number");
}

TEST(CandidateTable, TriplesEmptyCellsAndUnknownSequences) {
  const auto refs = read_default_intervals(write_temp("d.csv", "A,0.9,1.1\nB,1.9,2.1\n"));
  const auto path = write_temp("c.csv", "config,B,A\nc1,1.5/1.4/1.6,\nc2,failed,0.95\n");
  const auto scores = read_and_score_candidates(path, refs);
  ASSERT_EQ(scores.size(), 2u);
  // Columns are matched by name: c1 is failed on A and optimal on B.
  EXPECT_EQ(scores[0].verdicts[0], Verdict::failed);
  EXPECT_EQ(scores[0].verdicts[1], Verdict::optimal);
  EXPECT_EQ(scores[1].verdicts[0], Verdict::proximal);
  EXPECT_DOUBLE_EQ(scores[1].rates.failure, 50.0);

  const auto unknown = write_temp("c2.csv", "config,A,C\nc1,1,1\n");
  expect_input_error_at([&] { read_and_score_candidates(unknown, refs); }, unknown, 1, "'C'");
  const auto missing = write_temp("c3.csv", "config,A\nc1,1\n");
  expect_input_error_at([&] { read_and_score_candidates(missing, refs); }, missing, 1, "'B'");
  const auto badtriple = write_temp("c4.csv", "config,A,B\nc1,1/2,1\n");
  expect_input_error_at([&] { read_and_score_candidates(badtriple, refs); }, badtriple, 2,
                        "three parts");
  const auto order = write_temp("c5.csv", "config,A,B\n\n# comment\nc1,1,1.2/1.3/1.1\n");
  expect_input_error_at([&] { read_and_score_candidates(order, refs); }, order, 4, "lower <= mean");
}

TEST(SweepTable, Table32GoesThroughTheFileReader) {
  const auto runs = read_sweep(kData + "/thesis_table32.csv");
  ASSERT_EQ(runs.size(), 21u);
  EXPECT_EQ(runs[0].parameter, "ORBextractor.nFeatures");
  EXPECT_DOUBLE_EQ(runs[20].value, 3000.0);
  const auto bad = write_temp("sweep.csv", "p,1,0.5\np,2\n");
  expect_input_error_at([&] { read_sweep(bad); }, bad, 2, "columns");
  const auto failed = read_sweep(write_temp("sweep2.csv", "p,1,0.5\np,2,\np,3,0\n"));
  EXPECT_FALSE(failed[1].ate.has_value());
  EXPECT_FALSE(failed[2].ate.has_value());
}

}  // namespace
}  // namespace slamtune::method
