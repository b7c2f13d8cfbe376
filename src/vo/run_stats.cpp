#include "vo/run_stats.hpp"

#include <ctime>
#include <nlohmann/json.hpp>
#include <numeric>

namespace slamtune::vo {

std::string_view to_string(Stage stage) {
  switch (stage) {
    case Stage::load:
      return "load";
    case Stage::extract:
      return "extract";
    case Stage::stereo:
      return "stereo";
    case Stage::track:
      return "track";
    case Stage::mapping:
      return "mapping";
    case Stage::local_ba:
      return "local_ba";
    case Stage::count:
      break;
  }
  return "";
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double RunStats::total_seconds() const {
  return std::accumulate(seconds.begin(), seconds.end(), 0.0);
}

nlohmann::json to_json(const RunStats& s) {
  nlohmann::json stages = nlohmann::json::object();
  for (std::size_t i = 0; i < s.seconds.size(); ++i) {
    const auto stage = static_cast<Stage>(i);
    stages[std::string(to_string(stage))] = {
        {"seconds", s.seconds[i]},
        {"ms_per_frame", s.frames ? 1000.0 * s.seconds[i] / static_cast<double>(s.frames) : 0.0}};
  }
  const double total = s.total_seconds();
  return {
      {"frames", s.frames},
      {"tracked_frames", s.frames - s.failed_frames.size()},
      {"failed_frames", s.failed_frames},
      {"reinitialised_frames", s.reinitialised_frames},
      {"relocalisations", s.relocalisations},
      {"lost_beyond_recovery", s.lost_beyond_recovery},
      {"keyframes",
       {{"created", s.keyframes_created},
        {"in_map", s.keyframes_in_map},
        {"peak", s.keyframes_peak}}},
      {"map_points",
       {{"created", s.points_created}, {"in_map", s.points_in_map}, {"peak", s.points_peak}}},
      {"mean_features", s.mean_features},
      {"mean_stereo_matches", s.mean_stereo},
      {"mean_tracked_points", s.mean_tracked},
      {"time", stages},
      {"total_seconds", total},
      {"frames_per_second", total > 0 ? static_cast<double>(s.frames) / total : 0.0},
  };
}

}  // namespace slamtune::vo
