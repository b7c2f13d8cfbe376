#pragma once
// The parts of a study page that need every trial and run (method::collect_results: the
// recommendation, the convergence figure, Spearman and the sweeps, the test rates), drawn by
// the report's own section functions, off the request threads and cached per study by its
// change token: a request never waits for them longer than it is told to, it gets the last
// drawing (or "being computed") and the live update brings the new one. A large study is
// redrawn at most once per max(2 s, 5 x its last drawing time), so a study of 300,000 runs
// does not spend the server's time redrawing figures that change a pixel per run.

#include <condition_variable>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "serve/dashboard_json.hpp"
#include "storage/storage.hpp"
#include "studyfile/study_file.hpp"

namespace slamtune::serve {

struct FigureSnapshot {
  std::string token;       // the change token it was drawn at ("" : never drawn)
  std::string html;        // sections, ready to inline
  Json json;               // {"recommendation": ..., "tests": [...]} for the API
  double drawn_at = 0.0;   // unix seconds
  double seconds = 0.0;    // how long the drawing took
  bool computing = false;  // a newer drawing is on its way
  std::string error;       // why there are no figures (no study file, a read error)
};

class StudyFigures {
 public:
  using OpenStorage = std::function<std::unique_ptr<storage::Storage>()>;
  // `open` gives the drawing thread a connection of its own (requests keep theirs).
  explicit StudyFigures(OpenStorage open);
  ~StudyFigures();
  StudyFigures(const StudyFigures&) = delete;
  StudyFigures& operator=(const StudyFigures&) = delete;

  // The latest drawing of the study; asks for a new one when `token` differs from the one
  // drawn, and waits up to `wait` for it.
  FigureSnapshot get(const storage::StudyInfo& info,
                     std::shared_ptr<const studyfile::StudyFile> file, const std::string& token,
                     std::chrono::milliseconds wait);

 private:
  struct Entry {
    FigureSnapshot snapshot;
    std::string wanted;  // token asked for
    std::shared_ptr<const studyfile::StudyFile> file;
    storage::StudyInfo info;
    double next_allowed = 0.0;
  };
  void work();
  FigureSnapshot draw(const Entry& entry, const std::string& token);

  OpenStorage open_;
  std::unique_ptr<storage::Storage> storage_;  // the drawing thread's
  std::filesystem::path dir_;                  // scratch for the SVG files
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<storage::StudyId, Entry> entries_;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace slamtune::serve
