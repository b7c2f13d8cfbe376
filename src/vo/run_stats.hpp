#pragma once
// What one run of stvo reports besides its trajectory: frames whose tracking failed, keyframe and
// map-point counts, and wall time per pipeline stage.

#include <array>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string_view>
#include <vector>

namespace slamtune::vo {

enum class Stage { load, extract, stereo, track, mapping, local_ba, count };
std::string_view to_string(Stage stage);

struct RunStats {
  std::size_t frames = 0;
  std::vector<std::size_t> failed_frames;         // tracking failed (pose predicted)
  std::vector<std::size_t> reinitialised_frames;  // a new map was started here
  std::size_t relocalisations = 0;
  std::size_t keyframes_created = 0, keyframes_in_map = 0, keyframes_peak = 0;
  std::size_t points_created = 0, points_in_map = 0, points_peak = 0;
  std::size_t mean_features = 0, mean_stereo = 0, mean_tracked = 0;
  std::array<double, static_cast<std::size_t>(Stage::count)> seconds{};
  bool lost_beyond_recovery = false;

  double& time(Stage s) { return seconds[static_cast<std::size_t>(s)]; }
  double total_seconds() const;
};

nlohmann::json to_json(const RunStats& stats);

// CPU seconds used by the calling thread. Stage times are measured with it: it is what "frames
// per second on one core" means, and other processes competing for the machine do not inflate it.
double thread_cpu_seconds();

}  // namespace slamtune::vo
