// The importance analysis in the report and the exports: a table of main and pairwise effects
// of every train step with enough trials (so CSV, XLSX and JSON carry it), a section with the
// bars beside Spearman's and the verdict, and a figure whose long names stay inside it.
#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../method/model_executor.hpp"
#include "method/pipeline.hpp"
#include "report/plots.hpp"
#include "report/study_report.hpp"
#include "report/study_tables.hpp"
#include "report_test_files.hpp"

namespace slamtune::report {
namespace {

const std::string kStudy = R"(study: model-importance
seed: 7
target: {kind: stvo}
sequences:
  train: /data/train
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - sensitivity: {sequence: train, repeats: 2, top: 0}
  - train: {name: rs, sequences: [train], optimizer: {kind: random}, budget: {runs: 60},
            parameters: space}
)";

using testing::read_all;

class ImportanceReport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = testing::per_test_dir("slamtune_importance_report_test");
    file = studyfile::parse_study_file(kStudy, dir / "study.yaml");
    storage = storage::open_storage("sqlite::memory:");
    // The shared model: "a" matters, "b" barely, "c" only crashes (at c >= 1.8).
    method::testing::ModelExecutor executor(*storage);
    exec::StudyInputs setup;
    for (const auto* name : {"a", "b", "c"}) {
      setup.space.add(Parameter::thesis(name, ParamType::kFloat, ParamValue{1.0}));
    }
    setup.sequences["train"] = {"train", "/data/train", 0, 100, 100};
    std::ostringstream log;
    method::Pipeline(file, setup, *storage, executor, log, false).run();
    results = method::collect_results(file, *storage);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }

  std::filesystem::path dir;
  studyfile::StudyFile file;
  std::unique_ptr<storage::Storage> storage;
  method::StudyResults results;
};

TEST_F(ImportanceReport, EveryExportHasTheTableOfMainAndPairwiseEffects) {
  const auto tables = study_tables(results);
  const auto it = std::find_if(tables.begin(), tables.end(),
                               [](const Table& t) { return t.name == "importance_rs"; });
  ASSERT_NE(it, tables.end());
  // 3 main effects and 3 pairs, the main effects first, the largest ATE share first.
  ASSERT_EQ(it->rows.size(), 6u);
  EXPECT_EQ(std::get<std::string>(it->rows[0][0]), "main");
  EXPECT_EQ(std::get<std::string>(it->rows[0][1]), "a");
  EXPECT_EQ(std::get<std::string>(it->rows[3][0]), "interaction");
  EXPECT_FALSE(std::get<std::string>(it->rows[3][2]).empty());
  // Both shares were decomposed ("c" crashes some trials), so no cell is empty.
  for (const auto& row : it->rows) {
    for (std::size_t c = 3; c < row.size(); ++c)
      EXPECT_TRUE(std::holds_alternative<double>(row[c]));
  }
  export_study(results, ExportFormat::csv, dir / "csv");
  EXPECT_TRUE(std::filesystem::exists(dir / "csv" / "importance_rs.csv"));
  const auto json = read_all(export_study(results, ExportFormat::json, dir / "json").front());
  EXPECT_NE(json.find("\"importance_rs\""), std::string::npos);
}

TEST_F(ImportanceReport, ThePageHasTheSectionTheFigureAndTheVerdict) {
  const auto page = write_study_report(file, results, dir / "report");
  const std::string html = read_all(page);
  EXPECT_NE(html.find("Importance with interactions (fANOVA): 'rs'"), std::string::npos)
      << html.substr(0, 2000);
  EXPECT_NE(html.find("Against Spearman: "), std::string::npos);
  EXPECT_NE(html.find("Failures: whether each of the 60 trials failed"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "report" / "figures" / "importance_rs.svg"));
  EXPECT_TRUE(std::filesystem::exists(dir / "report" / "figures" / "importance_rs.png"));
}

TEST_F(ImportanceReport, LongNamesInTheFigureStayInsideIt) {
  // The parameters renamed after stvo's longest, so pairs are two long names.
  auto importance = method::train_step_importance(results.trains.front());
  const std::string names[] = {"keyframe_culling_redundant_observation_ratio",
                               "loop_closure_minimum_consistent_group_count",
                               "feature_extractor_pyramid_scale_factor"};
  for (auto* shares : {&importance.ate, &importance.failure}) {
    for (auto& e : shares->main_effects) e.parameter = names[e.parameter[0] - 'a'];
    for (auto& e : shares->interactions) {
      e.parameter = names[e.parameter[0] - 'a'];
      e.with = names[e.with[0] - 'a'];
    }
  }
  const auto png = dir / "importance-long-names.png";
  std::filesystem::create_directories(dir);
  plot_importance(importance, nullptr, png);
  cairo_surface_t* image = cairo_image_surface_create_from_png(png.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  const int w = cairo_image_surface_get_width(image), h = cairo_image_surface_get_height(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  const auto inked = [&](int x0, int y0, int x1, int y1) {
    int count = 0;
    for (int y = y0; y < y1; ++y) {
      const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
      for (int x = x0; x < x1; ++x) count += (row[x] & 0xffffffu) != 0xffffffu;
    }
    return count;
  };
  // Text cut by the figure's edge leaves ink in its outermost pixels.
  EXPECT_EQ(inked(0, h - 2, w, h), 0) << "bottom edge";
  EXPECT_EQ(inked(0, 0, 2, h), 0) << "left edge";
  EXPECT_EQ(inked(w - 2, 0, w, h), 0) << "right edge";
  cairo_surface_destroy(image);
}

}  // namespace
}  // namespace slamtune::report
