// The study report end to end on a model study: tables, figures (SVG and PNG), one
// self-contained page, the exports, and (when chromium is installed) a headless render that
// must not be blank.
#include "report/study_report.hpp"
#include "report_test_files.hpp"

#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "../method/model_executor.hpp"
#include "method/pipeline.hpp"
#include "report/study_tables.hpp"

namespace slamtune::report {
namespace {

const std::string kStudy = R"(study: model-report
seed: 5
workers: 2
target: {kind: stvo}
sequences:
  train: /data/train
  test-a: /data/test-a
  big: /data/big
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - baseline: {sequences: [train, test-a, big], repeats: 8}
  - sensitivity: {sequence: train, repeats: 2, top: 2, placebo: placebo}
  - train: {name: ga, sequences: [train], optimizer: {kind: ga, population: 8, generations: 3},
            budget: {runs: 100}}
  - select: {top: 2}
  - test: {name: full, sequences: [test-a, big], repeats: 4}
)";

using testing::read_all;

class StudyReport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = testing::per_test_dir("slamtune_study_report_test");
    file = studyfile::parse_study_file(kStudy, dir / "study.yaml");
    storage = storage::open_storage("sqlite::memory:");
    method::testing::ModelExecutor executor(*storage);
    exec::StudyInputs setup;
    setup.space.add(Parameter::thesis("a", ParamType::kFloat, ParamValue{1.0}));
    setup.space.add(Parameter::thesis("b", ParamType::kFloat, ParamValue{1.0}));
    setup.placebo = Parameter::thesis("placebo", ParamType::kFloat, ParamValue{1.0});
    for (const auto* name : {"train", "test-a", "big"}) {
      setup.sequences[name] = {name, std::string("/data/") + name, 0, 100, 100};
    }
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

TEST_F(StudyReport, TablesCoverEveryStep) {
  const auto tables = study_tables(results);
  std::set<std::string> names;
  for (const auto& t : tables) names.insert(t.name);
  for (const auto* n :
       {"baseline", "baseline_runs", "sensitivity", "sensitivity_points", "train_ga", "selection",
        "full_rates", "full_error_reduction", "full_runs"}) {
    EXPECT_TRUE(names.contains(n)) << n;
  }
  const auto baseline = baseline_table(*results.baseline);
  ASSERT_EQ(baseline.rows.size(), 3u);
  EXPECT_EQ(std::get<std::int64_t>(baseline.rows[0][1]), 8);
  const auto& trials = results.trains[0].trials;
  const auto train = train_table(results.trains[0]);
  EXPECT_EQ(train.row_count(), 24u);  // 8 x 3 generations
  std::size_t i = 0;
  train.for_each_row([&](const std::vector<Cell>& row) {
    EXPECT_EQ(std::get<std::int64_t>(row[0]), trials[i].optimizer_id);
    if (trials[i].objective) {
      EXPECT_EQ(std::get<double>(row[6]), *trials[i].objective);
    }
    EXPECT_EQ(std::get<std::int64_t>(row[7]), static_cast<std::int64_t>(trials[i].runs));
    ++i;
  });
  EXPECT_EQ(i, 24u);
  // The page's table: the best trials first, by objective.
  const auto best = best_trials_table(results.trains[0], 5);
  ASSERT_EQ(best.row_count(), 5u);
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& t : trials) {
    if (t.objective) lowest = std::min(lowest, *t.objective);
  }
  EXPECT_EQ(std::get<double>(best.rows[0][6]), lowest);
  for (std::size_t k = 1; k < best.rows.size(); ++k) {
    EXPECT_LE(std::get<double>(best.rows[k - 1][6]), std::get<double>(best.rows[k][6]));
  }
  EXPECT_EQ(best_trials_table(results.trains[0], 100).row_count(), 24u);
}

TEST_F(StudyReport, PageIsSelfContainedAndFiguresExistInBothFormats) {
  const auto page = write_study_report(file, results, dir / "report");
  const std::string html = read_all(page);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("Spearman"), std::string::npos);
  // This study has no validate step: the page says first that nothing is recommended, before
  // any trained config appears.
  const auto no_recommendation = html.find("No recommendation: no config has been shown");
  ASSERT_NE(no_recommendation, std::string::npos);
  EXPECT_LT(no_recommendation, html.find("<h2>Summary</h2>"));
  EXPECT_LT(no_recommendation, html.find("<h2>Training</h2>"));
  // The model crashes at a >= 1.9: the sensitivity section lists those values and counts them.
  EXPECT_NE(html.find("Swept values at which runs failed"), std::string::npos);
  EXPECT_NE(html.find("fails at 2 of 21 values"), std::string::npos);
  // The page names the interval rule behind the default's CIs.
  EXPECT_NE(html.find("Interval rule: Student t on the mean (the thesis's rule"),
            std::string::npos);
  EXPECT_NE(html.find("Rates on the test set of 'full'"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  for (const auto* f : {"sensitivity", "sweeps", "convergence", "test_full"}) {
    EXPECT_GT(std::filesystem::file_size(dir / "report" / "figures" / (std::string(f) + ".svg")),
              1000u)
        << f;
    EXPECT_GT(std::filesystem::file_size(dir / "report" / "figures" / (std::string(f) + ".png")),
              1000u)
        << f;
  }
  // Exports: one workbook, one JSON, a CSV per table.
  EXPECT_EQ(export_study(results, ExportFormat::xlsx, dir / "x").size(), 1u);
  const auto json = export_study(results, ExportFormat::json, dir / "j");
  EXPECT_NE(read_all(json[0]).find("\"train_ga\""), std::string::npos);
  EXPECT_EQ(export_study(results, ExportFormat::csv, dir / "c").size(),
            study_tables(results).size());
}

std::string find_chromium() {
  for (const auto* path :
       {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"}) {
    if (std::filesystem::exists(path)) return path;
  }
  return {};
}

TEST_F(StudyReport, RendersInHeadlessChromiumAndIsNotBlank) {
  const std::string chromium = find_chromium();
  if (chromium.empty()) GTEST_SKIP() << "chromium not installed (apt-get install chromium)";
  const auto page = write_study_report(file, results, dir / "report");
  const auto profile = dir / "chromium-profile";
  const auto shot = dir / "shot.png";
  std::filesystem::create_directories(profile);
  const std::string command =
      chromium +
      " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --hide-scrollbars --window-size=1200,1600 --user-data-dir=" +
      profile.string() + " --screenshot=" + shot.string() + " file://" + page.string() + " > " +
      (dir / "chromium.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_all(dir / "chromium.log");
  ASSERT_TRUE(std::filesystem::exists(shot)) << read_all(dir / "chromium.log");
  cairo_surface_t* image = cairo_image_surface_create_from_png(shot.c_str());
  ASSERT_EQ(cairo_surface_status(image), CAIRO_STATUS_SUCCESS);
  const int width = cairo_image_surface_get_width(image);
  const int height = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  std::size_t dark = 0;
  std::set<std::uint32_t> colours;
  for (int y = 0; y < height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < width; ++x) {
      const std::uint32_t p = row[x] & 0xffffffu;
      colours.insert(p);
      const int lum = static_cast<int>(((p >> 16) & 255) + ((p >> 8) & 255) + (p & 255));
      if (lum < 3 * 200) ++dark;
    }
  }
  cairo_surface_destroy(image);
  EXPECT_EQ(width, 1200);
  // Text, tables and figures: a blank (all white) page has one colour and no dark pixel.
  EXPECT_GT(colours.size(), 20u);
  EXPECT_GT(static_cast<double>(dark) / (width * static_cast<double>(height)), 0.005);
}

}  // namespace
}  // namespace slamtune::report
