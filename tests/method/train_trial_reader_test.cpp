#include "method/train_trial_reader.hpp"

#include <gtest/gtest.h>

#include <string>

namespace slamtune::method {
namespace {

// The row's views point into `config` and `attributes`, which must outlive it.
storage::StoredTrial row_of(const std::string& config, const std::string& attributes) {
  storage::StoredTrial row;
  row.id = 7;
  row.number = 3;
  row.key = "trial/5";
  row.config = config;
  row.attributes = attributes;
  row.state = storage::TrialState::complete;
  row.objective = 0.25;
  return row;
}

TEST(TrainTrialReader, ReadsWhatThePipelineStores) {
  const std::string config = R"({"b":true,"k":3,"mode":"fast","x":0.125})";
  const std::string attributes =
      R"({"confirms":true,"frames_fraction":0.5,"group":2,"optimizer_id":5,"repeats":3,)"
      R"("resource":0.5,"stage":1,"runs_summary":{"failure":"","finished_at":20.5,)"
      R"("run_seconds":1.75,"runs":3,"sequence_means":{"a":0.2,"b":null},"started_at":10.0}})";
  TrainTrialReader reader;
  const auto read = reader.read(row_of(config, attributes));
  const auto& view = read.view;
  EXPECT_EQ(view.config, (Config{{"b", ParamValue{true}},
                                 {"k", ParamValue{std::int64_t{3}}},
                                 {"mode", ParamValue{std::string("fast")}},
                                 {"x", ParamValue{0.125}}}));
  EXPECT_EQ(view.optimizer_id, 5);
  EXPECT_EQ(view.frames_fraction, 0.5);
  EXPECT_EQ(view.repeats, 3);
  EXPECT_EQ(view.group, 2);
  EXPECT_EQ(view.stage, 1);
  EXPECT_TRUE(view.confirms);
  EXPECT_TRUE(view.finished);
  EXPECT_EQ(view.objective, 0.25);
  ASSERT_TRUE(read.summary.has_value());
  EXPECT_EQ(read.summary->runs, 3u);
  EXPECT_EQ(read.summary->run_seconds, 1.75);
  EXPECT_EQ(read.summary->started_at, 10.0);
  EXPECT_EQ(read.summary->finished_at, 20.5);
  EXPECT_EQ(read.summary->sequence_means.at("a"), 0.2);
  EXPECT_FALSE(read.summary->sequence_means.at("b").has_value());

  // Applied to the view, every training sequence gets a mean or nullopt.
  auto applied = view;
  auto summary = *read.summary;
  std::vector<std::optional<double>> means(3, 9.0);
  apply_summary(applied, std::move(summary), {"c", "a", "b"}, means.data());
  EXPECT_EQ(applied.runs, 3u);
  EXPECT_EQ(applied.finished_at, 20.5);
  EXPECT_FALSE(means[0].has_value());  // c: not in the summary
  EXPECT_EQ(means[1], 0.2);            // a
  EXPECT_FALSE(means[2].has_value());  // b: stored as failed
}

TEST(TrainTrialReader, ATrialWithoutSummaryOrAttributesReadsWithDefaults) {
  TrainTrialReader reader;
  const std::string config = R"({"x":1.5})";  // the row's views point into it
  for (const std::string attributes : {"", "null", "{}"}) {
    auto row = row_of(config, attributes);
    row.state = storage::TrialState::failed;
    const auto read = reader.read(row);
    EXPECT_FALSE(read.summary.has_value()) << attributes;
    EXPECT_EQ(read.view.optimizer_id, -1);
    EXPECT_EQ(read.view.frames_fraction, 1.0);
    EXPECT_TRUE(read.view.finished);
    EXPECT_FALSE(read.view.objective.has_value());  // failed: no objective whatever is stored
  }
}

TEST(TrainTrialReader, MalformedJsonNamesTheTrial) {
  TrainTrialReader reader;
  const auto message = [&](const std::string& config, const std::string& attributes) {
    try {
      reader.read(row_of(config, attributes));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  for (const auto& [config, attributes] : {std::pair<std::string, std::string>{R"({"x":)", "{}"},
                                           {R"({"x":[1,2]})", "{}"},
                                           {R"({"x":1})", R"({"optimizer_id":"five"})"},
                                           {R"({"x":1})", R"({"runs_summary":{"runs":)"}}) {
    const auto text = message(config, attributes);
    EXPECT_NE(text.find("trial 'trial/5' (number 3)"), std::string::npos)
        << config << " " << attributes << ": " << text;
  }
}

// What the runs cost (issue 34) is summarised and read back; a summary stored before has none.
TEST(TrainTrialReader, SummaryCarriesTheRunsCost) {
  TrialRunSummaryBuilder builder;
  for (const auto& [cpu, rss] : {std::pair{2.0, 1000}, std::pair{4.0, 3000}}) {
    storage::RunRecord run;
    run.state = storage::RunState::finished;
    run.spec.sequence = "a";
    run.spec.first_frame = 50;
    run.spec.end_frame = 150;
    storage::RunResultRecord result;
    result.outcome = target::Outcome::ok;
    result.metrics = {{"ate_rmse", 0.2}};
    result.cpu_seconds = cpu;
    result.peak_rss_kb = rss;
    run.result = result;
    builder.add(run);
  }
  const auto summary = builder.finish({"a"});
  EXPECT_EQ(summary.frames, 200);
  EXPECT_EQ(summary.peak_rss_kb, 3000);
  EXPECT_DOUBLE_EQ(*summary.cpu_seconds_per_frame(), 0.03);
  const std::string config = R"({"x":1})";
  const std::string attributes =
      nlohmann::json{{"optimizer_id", 0}, {kRunsSummaryAttribute, summary_json(summary)}}.dump();
  TrainTrialReader reader;
  auto read = reader.read(row_of(config, attributes));
  ASSERT_TRUE(read.summary);
  EXPECT_EQ(read.summary->frames, 200);
  EXPECT_EQ(read.summary->peak_rss_kb, 3000);
  std::vector<std::optional<double>> means(1);
  auto view = read.view;
  apply_summary(view, std::move(*read.summary), {"a"}, means.data());
  ASSERT_TRUE(view.cpu_seconds_per_frame);
  EXPECT_DOUBLE_EQ(*view.cpu_seconds_per_frame, 0.03);

  const std::string old_attributes =
      R"({"optimizer_id":1,"runs_summary":{"failure":"","finished_at":2.0,"run_seconds":1.0,)"
      R"("runs":1,"sequence_means":{"a":0.2},"started_at":1.0}})";
  auto old = reader.read(row_of(config, old_attributes));
  auto old_view = old.view;
  apply_summary(old_view, std::move(*old.summary), {"a"}, means.data());
  EXPECT_FALSE(old_view.cpu_seconds_per_frame);
}

}  // namespace
}  // namespace slamtune::method
