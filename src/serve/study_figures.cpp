#include "serve/study_figures.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>

#include "core/input_error.hpp"
#include "method/recommendation.hpp"
#include "method/study_results.hpp"
#include "report/html_page.hpp"
#include "report/pareto_report.hpp"
#include "report/study_sections.hpp"

namespace slamtune::serve {
namespace {

std::string section_html(const report::Section& section, std::size_t& figures) {
  return "<section><h2>" + report::html_escape(section.heading) + "</h2>\n" +
         report::render_section_body(section, figures) + "</section>\n";
}

constexpr double kMinRedrawSeconds = 2.0;
constexpr double kRedrawCostFactor = 5.0;

}  // namespace

StudyFigures::StudyFigures(OpenStorage open)
    : open_(std::move(open)),
      dir_(std::filesystem::temp_directory_path() /
           fmt::format("slamtune-serve-{}-{}", ::getpid(), static_cast<const void*>(this))),
      worker_([this] { work(); }) {}

StudyFigures::~StudyFigures() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  worker_.join();
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

FigureSnapshot StudyFigures::get(const storage::StudyInfo& info,
                                 std::shared_ptr<const studyfile::StudyFile> file,
                                 const std::string& token, std::chrono::milliseconds wait) {
  std::unique_lock lock(mutex_);
  auto& entry = entries_[info.id];
  entry.info = info;
  entry.file = std::move(file);
  if (entry.snapshot.token != token && entry.wanted != token) {
    entry.wanted = token;
    changed_.notify_all();
  }
  // Only a study never drawn waits (its first page): later requests get the last drawing at
  // once and the live update brings the next.
  if (entry.snapshot.token.empty()) {
    changed_.wait_for(lock, wait, [&] { return !entry.snapshot.token.empty() || stopping_; });
  }
  FigureSnapshot out = entry.snapshot;
  out.computing = entry.snapshot.token != entry.wanted;
  return out;
}

void StudyFigures::work() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    // The first study whose wanted drawing is newer than its last one and whose pause is over.
    Entry* next = nullptr;
    double wake = 0.0;
    const double now = now_unix();
    for (auto& [id, entry] : entries_) {
      if (entry.wanted.empty() || entry.wanted == entry.snapshot.token) continue;
      if (entry.next_allowed <= now) {
        next = &entry;
        break;
      }
      wake = wake == 0.0 ? entry.next_allowed : std::min(wake, entry.next_allowed);
    }
    if (!next) {
      if (wake > 0.0) {
        changed_.wait_for(lock, std::chrono::duration<double>(wake - now));
      } else {
        changed_.wait(lock);
      }
      continue;
    }
    const Entry copy = *next;
    const std::string token = copy.wanted;
    const storage::StudyId id = copy.info.id;
    lock.unlock();
    FigureSnapshot drawn = draw(copy, token);
    lock.lock();
    auto& entry = entries_[id];
    entry.next_allowed =
        now_unix() + std::max(kMinRedrawSeconds, kRedrawCostFactor * drawn.seconds);
    entry.snapshot = std::move(drawn);
    changed_.notify_all();
  }
}

FigureSnapshot StudyFigures::draw(const Entry& entry, const std::string& token) {
  FigureSnapshot out;
  out.token = token;
  const auto start = std::chrono::steady_clock::now();
  if (!entry.file) {
    out.error =
        "no study file: the figures need the study's steps (start serve with STUDY.yaml, or keep "
        "the file named in the study's attributes readable)";
    out.drawn_at = now_unix();
    return out;
  }
  try {
    if (!storage_) storage_ = open_();
    const auto results = method::collect_results(*entry.file, *storage_);
    const auto dir = dir_ / std::to_string(entry.info.id);
    std::filesystem::create_directories(dir);
    const report::FigureFiles files{dir, false};
    std::size_t figures = 0;
    out.html += section_html(report::recommendation_section(*entry.file, results), figures);
    Json recommendation = nullptr;
    try {
      recommendation =
          Json::parse(method::recommendation_json(method::recommend(*entry.file, results)).dump());
    } catch (const InputError& e) {
      recommendation = Json{{"available", false}, {"reason", e.what()}};
    }
    if (!results.trains.empty()) {
      report::Section training{"Convergence", {}, {}, {}};
      training.figures.push_back(report::convergence_figure(*entry.file, results, files));
      out.html += section_html(training, figures);
    }
    // The accuracy-speed front of every train step, as it grows (issue 34): each trial's
    // training objective against its CPU seconds per frame. The page shows it as a table (a
    // few rows, redrawn with every change); the report draws the figures.
    Json fronts = Json::array();
    report::Section front_section{"Accuracy and speed: the training front", {}, {}, {}};
    for (const auto& train : results.trains) {
      const auto stage = report::training_stage(train);
      if (stage.points.empty()) continue;
      Json front = Json::array();
      for (const auto& p : report::pareto_front_of(stage.points)) {
        front.push_back(Json{
            {"config", p.config}, {"objective", p.accuracy}, {"cpu_seconds_per_frame", p.cost}});
      }
      fronts.push_back(Json{{"step", train.name}, {"front", std::move(front)}});
      front_section.tables.push_back(report::non_dominated_table(
          stage, std::nullopt, "training_objective", "cpu_seconds_per_frame"));
    }
    if (!front_section.tables.empty()) out.html += section_html(front_section, figures);
    if (auto sensitivity = report::sensitivity_section(results, files)) {
      out.html += section_html(*sensitivity, figures);
    }
    Json tests = Json::array();
    for (const auto& test : results.tests) {
      out.html += section_html(report::test_section(*entry.file, results, test, files), figures);
      Json candidates = Json::array();
      for (const auto& c : test.candidates) {
        candidates.push_back(Json{{"name", c.score.name},
                                  {"optimal", c.score.rates.optimal},
                                  {"proximal", c.score.rates.proximal},
                                  {"under_performing", c.score.rates.under_performing},
                                  {"success", c.score.rates.success},
                                  {"failure", c.score.rates.failure}});
      }
      tests.push_back(Json{{"name", test.name}, {"candidates", std::move(candidates)}});
    }
    out.json = Json{{"recommendation", std::move(recommendation)},
                    {"tests", std::move(tests)},
                    {"fronts", std::move(fronts)}};
  } catch (const std::exception& e) {
    out.error = std::string("figures could not be drawn: ") + e.what();
    storage_.reset();  // a fresh connection next time
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.drawn_at = now_unix();
  return out;
}

}  // namespace slamtune::serve
