#pragma once
// Progress of a drain on stderr: on a terminal one bar redrawn in place (done/total, outcomes,
// rate, ETA); otherwise one plain line per finished run, fit for logs and CI.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

#include "storage/storage.hpp"

namespace slamtune::exec {

class Progress {
 public:
  // `bar` true: redraw a bar; false: plain lines. `total` runs are expected in this drain;
  // kUnknownTotal for a worker, whose queue grows while it runs (lines then count without a
  // total: "run 7", not "run 7/6").
  static constexpr std::int64_t kUnknownTotal = -1;
  Progress(bool bar, std::int64_t total, std::FILE* out = stderr);
  void run_finished(const storage::RunRecord& run, const storage::RunResultRecord& result);
  // A result storage refused: this worker had lost its claim (it was declared dead and the run
  // went back to the queue), so another worker's result counts.
  void run_refused(const storage::RunRecord& run, const storage::RunResultRecord& result);
  void redraw();  // refreshes the bar (rate and ETA move even when nothing finishes)
  void finish();

  // "1m07s", "3.2s", "2h05m".
  static std::string format_duration(double seconds);

 private:
  void draw_bar_locked();

  bool bar_;
  std::int64_t total_;
  std::FILE* out_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::int64_t done_ = 0, ok_ = 0, failed_ = 0, interrupted_ = 0;
  bool drawn_ = false;
};

}  // namespace slamtune::exec
