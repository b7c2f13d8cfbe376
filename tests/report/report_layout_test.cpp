// The HTML report must fit a 1400 px wide browser window: a copy of the page with a small
// script is loaded in headless Chromium, the script measures what is visible past the
// viewport's right edge and writes its verdict into the DOM, read back with --dump-dom. The
// study has long parameter names (so configs are long unbreakable strings) and five swept
// parameters (a 2x3 grid of sweeps). Screenshots stay in the build's test-scratch/report/layout
// for a person to look at: the first screen, and on failure the whole page.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "../method/model_executor.hpp"
#include "method/pipeline.hpp"
#include "report/study_report.hpp"
#include "report_test_files.hpp"

namespace slamtune::report {
namespace {

// install-deps.sh installs Debian's chromium here; no other browser is looked for.
const std::filesystem::path kChromium = "/usr/bin/chromium";

const std::string kLongA = "keyframe_culling_redundant_observation_ratio";
const std::string kLongB = "loop_closure_minimum_consistent_group_count";
const std::string kPlacebo = "placebo_parameter_that_the_target_never_reads";

const std::string kStudy = R"(study: model-layout
seed: 11
workers: 2
target: {kind: stvo}
sequences:
  train: /data/train
  test-a: /data/test-a
  test-b: /data/test-b
space:
  a: {type: float, default: 1.0, min: 0.5, max: 2.0}
steps:
  - baseline: {sequences: [train, test-a, test-b], repeats: 4}
  - sensitivity: {sequence: train, repeats: 2, top: 4,
                  placebo: placebo_parameter_that_the_target_never_reads}
  - train: {name: ga, sequences: [train], optimizer: {kind: ga, population: 8, generations: 2},
            budget: {runs: 100}}
  - select: {top: 2}
  - test: {name: full, sequences: [test-a, test-b], repeats: 2}
)";

// Runs on load. What counts is what is visible: an element inside a box that clips or scrolls
// horizontally (a table's own scroll box, an inline SVG) is measured only up to that box's
// right edge. Elements inside an SVG are left to the SVG element itself, which clips them. The
// verdict lists the outermost offenders (a wide table, not each of its cells), widest first.
const std::string kCheckScript = R"js(<script>
addEventListener('load', () => {
  const edge = document.documentElement.clientWidth;
  const over = new Map();
  for (const el of document.body.querySelectorAll('*')) {
    if (el.ownerSVGElement) continue;
    const box = el.getBoundingClientRect();
    if (box.width === 0 && box.height === 0) continue;
    let right = box.right + scrollX;
    for (let a = el.parentElement; a && a !== document.body; a = a.parentElement) {
      if (getComputedStyle(a).overflowX !== 'visible') {
        right = Math.min(right, a.getBoundingClientRect().right + scrollX);
      }
    }
    if (right > edge + 0.5) over.set(el, right);
  }
  const outermost = [...over].filter(([el]) => !over.has(el.parentElement));
  outermost.sort((x, y) => y[1] - x[1]);
  const describe = ([el, right]) => {
    const text = (el.textContent || '').trim().replace(/\s+/g, ' ').slice(0, 60);
    return `${el.tagName.toLowerCase()} right ${Math.round(right)} (+${
        Math.round(right - edge)} px) "${text}"`;
  };
  const verdict = document.createElement('pre');
  verdict.id = 'layout-verdict';
  verdict.textContent = [`client_width ${edge}`,
                         `scroll_width ${document.documentElement.scrollWidth}`,
                         `scroll_height ${document.documentElement.scrollHeight}`,
                         `offenders ${over.size}`, ...outermost.map(describe)].join('\n');
  document.body.appendChild(verdict);
});
</script>
)js";

using testing::read_all;

// The verdict's lines are "key value..." ; the number after `key`, or -1.
long number_after(const std::string& verdict, const std::string& key) {
  const auto at = verdict.find(key + " ");
  if (at == std::string::npos) return -1;
  return std::stol(verdict.substr(at + key.size() + 1));
}

class ReportLayout : public ::testing::Test {
 protected:
  void SetUp() override {
    // Under the build folder, not /tmp, and kept after the test: the screenshot is for people.
    dir = std::filesystem::path(SLAMTUNE_BINARY_DIR) / "test-scratch" / "report" / "layout";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    file = studyfile::parse_study_file(kStudy, dir / "study.yaml");
    storage = storage::open_storage("sqlite::memory:");
    method::testing::ModelExecutor executor(*storage);
    exec::StudyInputs setup;
    for (const auto& name : {std::string("a"), std::string("b"), kLongA, kLongB}) {
      setup.space.add(Parameter::thesis(name, ParamType::kFloat, ParamValue{1.0}));
    }
    setup.placebo = Parameter::thesis(kPlacebo, ParamType::kFloat, ParamValue{1.0});
    for (const auto* name : {"train", "test-a", "test-b"}) {
      setup.sequences[name] = {name, std::string("/data/") + name, 0, 100, 100};
    }
    std::ostringstream log;
    method::Pipeline(file, setup, *storage, executor, log, false).run();
    results = method::collect_results(file, *storage);
  }

  // Headless chromium bounded in time; returns its exit status (124: timed out). The sandbox
  // cannot start as root (CI containers), hence --no-sandbox.
  int chromium(const std::string& arguments, const std::filesystem::path& output) const {
    const std::string command =
        "timeout 60 " + kChromium.string() +
        " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
        " --disable-background-networking --disable-component-update --disable-sync"
        " --hide-scrollbars --user-data-dir=" +
        (dir / "chromium-profile").string() + " " + arguments + " > " + output.string() + " 2> " +
        (dir / "chromium.log").string();
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  std::filesystem::path dir;
  studyfile::StudyFile file;
  std::unique_ptr<storage::Storage> storage;
  method::StudyResults results;
};

TEST_F(ReportLayout, NothingIsWiderThanAWindowOf1400Pixels) {
  if (!std::filesystem::exists(kChromium)) {
    GTEST_SKIP() << kChromium << " not found: scripts/install-deps.sh installs chromium";
  }
  ASSERT_TRUE(results.sensitivity.has_value());
  ASSERT_EQ(results.sensitivity->influences.size(), 5u);
  const auto page = write_study_report(file, results, dir / "report");

  std::string html = read_all(page);
  const auto body_end = html.rfind("</body>");
  ASSERT_NE(body_end, std::string::npos);
  html.insert(body_end, kCheckScript);
  const auto checked = dir / "report" / "layout-check.html";
  std::ofstream(checked, std::ios::binary) << html;

  // One chromium for the verdict and a screenshot of the first screen (starting chromium is
  // most of this test's time).
  const auto dom = dir / "dom.html";
  const auto shot = dir / "report-1400x1000.png";
  const int status =
      chromium(fmt::format("--window-size=1400,1000 --screenshot={} --dump-dom file://{}",
                           shot.string(), checked.string()),
               dom);
  ASSERT_NE(status, 124) << "chromium did not finish within 60 s:\n"
                         << read_all(dir / "chromium.log");
  ASSERT_EQ(status, 0) << read_all(dir / "chromium.log");
  const std::string text = read_all(dom);
  const std::string marker = "<pre id=\"layout-verdict\">";
  const auto open = text.find(marker);
  const auto close = text.find("</pre>", open);
  ASSERT_TRUE(open != std::string::npos && close != std::string::npos)
      << "the check script left no verdict in the page; chromium said:\n"
      << read_all(dir / "chromium.log");
  const std::string verdict = text.substr(open + marker.size(), close - open - marker.size());
  std::cout << "layout at 1400 px:\n" << verdict << "\nscreenshot: " << shot.string() << "\n";

  EXPECT_EQ(number_after(verdict, "client_width"), 1400);
  EXPECT_LE(number_after(verdict, "scroll_width"), number_after(verdict, "client_width"))
      << verdict;
  EXPECT_EQ(number_after(verdict, "offenders"), 0) << verdict;
  if (HasFailure()) {
    // The offender is usually further down than the first screen: the whole page, at the same
    // width, for a person to look at.
    const long height = std::clamp(number_after(verdict, "scroll_height"), 1000L, 30000L);
    const auto whole = dir / "report-1400-whole-page.png";
    chromium(fmt::format("--window-size=1400,{} --screenshot={} file://{}", height, whole.string(),
                         page.string()),
             dir / "screenshot.log");
    std::cout << "whole page: " << whole.string() << "\n";
  }
}

}  // namespace
}  // namespace slamtune::report
