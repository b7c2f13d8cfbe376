#include "exec/progress.hpp"

#include <fmt/format.h>
#include <cmath>

namespace slamtune::exec {

Progress::Progress(bool bar, std::int64_t total, std::FILE* out)
    : bar_(bar), total_(total), out_(out), start_(std::chrono::steady_clock::now()) {}

std::string Progress::format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 60) return fmt::format("{:.1f}s", seconds);
  const auto total = static_cast<long long>(std::llround(seconds));
  if (total < 3600) return fmt::format("{}m{:02}s", total / 60, total % 60);
  return fmt::format("{}h{:02}m", total / 3600, (total % 3600) / 60);
}

void Progress::run_finished(const storage::RunRecord& run, const storage::RunResultRecord& result) {
  std::lock_guard lock(mutex_);
  ++done_;
  if (result.outcome == target::Outcome::ok)
    ++ok_;
  else if (result.outcome == target::Outcome::interrupted)
    ++interrupted_;
  else
    ++failed_;
  if (bar_) {
    draw_bar_locked();
    return;
  }
  std::string what(target::to_string(result.outcome));
  if (const auto ate = result.ate_rmse()) what += fmt::format(" ate_rmse={:.6g}", *ate);
  if (!result.cause.empty() && result.outcome != target::Outcome::ok)
    what += " (" + result.cause + ")";
  const std::string count =
      total_ == kUnknownTotal ? fmt::format("{}", done_) : fmt::format("{}/{}", done_, total_);
  fmt::print(out_, "slamtune: run {} id={} {} frames {}:{} seed={} repeat={}: {} [{:.2f} s]\n",
             count, run.id, run.spec.sequence, run.spec.first_frame, run.spec.end_frame,
             run.spec.seed, run.spec.repeat, what, result.wall_seconds);
  std::fflush(out_);
}

void Progress::run_refused(const storage::RunRecord& run, const storage::RunResultRecord& result) {
  std::lock_guard lock(mutex_);
  if (bar_ && drawn_) fmt::print(out_, "\n");
  fmt::print(out_,
             "slamtune: run id={} {} seed={} repeat={}: result refused ({} after {:.2f} s): "
             "this worker lost its claim (silent past the heartbeat limit, or declared dead), "
             "so the run went back to the queue and another attempt counts\n",
             run.id, run.spec.sequence, run.spec.seed, run.spec.repeat,
             target::to_string(result.outcome), result.wall_seconds);
  std::fflush(out_);
}

void Progress::redraw() {
  std::lock_guard lock(mutex_);
  if (bar_) draw_bar_locked();
}

void Progress::draw_bar_locked() {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0.0;
  const double eta = rate > 0 && total_ >= 0 ? static_cast<double>(total_ - done_) / rate : NAN;
  constexpr int kWidth = 28;
  const int filled =
      total_ > 0 ? static_cast<int>(kWidth * std::min<std::int64_t>(done_, total_) / total_) : 0;
  const std::string bar = std::string(static_cast<std::size_t>(filled), '#') +
                          std::string(static_cast<std::size_t>(kWidth - filled), '.');
  fmt::print(out_, "\r[{}] {}/{} ok {} failed {}{} | {:.2f} runs/s | ETA {}   ", bar, done_, total_,
             ok_, failed_,
             interrupted_ ? fmt::format(" interrupted {}", interrupted_) : std::string(), rate,
             done_ >= total_ ? "0s" : format_duration(eta));
  std::fflush(out_);
  drawn_ = true;
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  if (bar_ && drawn_) {
    draw_bar_locked();
    fmt::print(out_, "\n");
    std::fflush(out_);
  }
}

}  // namespace slamtune::exec
