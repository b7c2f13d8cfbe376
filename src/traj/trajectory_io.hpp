#pragma once
// Reading and writing trajectory files: KITTI (12 numbers per line, row-major 3x4 [R|t], stamps
// from an optional separate times file), TUM (`t x y z qx qy qz qw`, `#` comments, whitespace
// or commas) and EuRoC ground-truth CSV (ns stamp, position, quaternion w first, header line).
//
// Every problem in a file is an InputError naming the file, the 1-based line and what to change:
// wrong column count, text where a number belongs, NaN/inf, an empty file, stamps going
// backwards, a zero quaternion. Duplicated stamps are not an error: by default every pose is
// kept, as evo keeps them (ReadOptions::drop_duplicate_stamps keeps the first of each stamp),
// and one warning says how many. Rotations are re-orthonormalised and
// quaternions normalised on load. Numbers are parsed with std::from_chars; the file is read in
// large blocks, never with an iostream per number.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "traj/trajectory.hpp"

namespace slamtune::traj {

enum class TrajectoryFormat { automatic, kitti, tum, euroc };

// "auto", "kitti", "tum", "euroc" (case-insensitive); anything else is an InputError naming
// `option` (e.g. "--ref-format") and the accepted values.
TrajectoryFormat parse_format(std::string_view text, const std::string& option = "format");
std::string_view to_string(TrajectoryFormat format);

// Guesses the format from the content: 12 numbers -> KITTI; EuRoC header or an integer ns stamp
// (>= 1e12) in a comma-separated line -> EuRoC; 8 numbers -> TUM. InputError when none fits.
TrajectoryFormat detect_format(const std::filesystem::path& file);

// Receives non-fatal findings (duplicated stamps). The default prints "slamtune: warning: ..."
// on stderr.
using WarningSink = std::function<void(const std::string&)>;
void warn_on_stderr(const std::string& message);

struct ReadOptions {
  TrajectoryFormat format = TrajectoryFormat::automatic;
  // KITTI only: a file with one stamp in seconds per pose; other formats carry their own stamps
  // and reject a times file.
  std::optional<std::filesystem::path> times;
  // KITTI only: keep the rotation matrices as written (Trajectory::file_rotations), for evo's
  // arithmetic in RPE and rotation errors. Costs 72 bytes per pose.
  bool keep_file_rotations = false;
  // Store positions (and stamps) only: rotations are still checked (a zero quaternion or a
  // singular KITTI rotation is still an error) but not kept, so Trajectory::orientations stays
  // empty. For translation APE on large files: 32 bytes less per pose to allocate and touch.
  bool positions_only = false;
  // Keep only the first pose of each run of equal stamps. Off by default: evo keeps every pose,
  // and its figures are the reference.
  bool drop_duplicate_stamps = false;
  WarningSink warn = warn_on_stderr;
};

Trajectory read_trajectory(const std::filesystem::path& file, const ReadOptions& options);
Trajectory read_trajectory(const std::filesystem::path& file,
                           TrajectoryFormat format = TrajectoryFormat::automatic,
                           const std::optional<std::filesystem::path>& times = {},
                           const WarningSink& warn = warn_on_stderr);

// KITTI: 12 numbers per line (stamps, if any, are not written; see write_times).
void write_kitti(const Trajectory& trajectory, const std::filesystem::path& file);
// TUM: `t x y z qx qy qz qw`; a stamp-less trajectory is written with stamps 0, 1, 2, ...
void write_tum(const Trajectory& trajectory, const std::filesystem::path& file);
// TUM with the stamps given in integer nanoseconds, written as exact decimal seconds
// ("1403636579.763555584"): a double holds a 2014 stamp only to ~0.2 us. One stamp per pose.
void write_tum_nanoseconds(const Trajectory& trajectory, const std::vector<std::int64_t>& stamps_ns,
                           const std::filesystem::path& file);
// "1403636579.763555584": the exact decimal seconds of a nanosecond stamp.
std::string nanoseconds_as_seconds(std::int64_t stamp_ns);
// One stamp per line (the KITTI times file).
void write_times(const Trajectory& trajectory, const std::filesystem::path& file);

}  // namespace slamtune::traj
