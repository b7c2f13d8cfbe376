#pragma once
// Options and steps shared by the trajectory verbs (ape, rpe, drift): reading the pair,
// association options, the plain-text table. Header-only so each verb stays one file.

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cctype>
#include <filesystem>
#include <future>
#include <optional>
#include <string>

#include "core/input_error.hpp"
#include "traj/ape.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::cli {

struct TrajPairOptions {
  std::string ref_file, est_file;
  std::string ref_format = "auto", est_format = "auto";
  std::string ref_times, est_times;
  double max_diff = -1.0;
  double offset = 0.0;
  std::string assoc = "evo";
  std::string align = "none";
  std::size_t n_to_align = 0;
  std::string relation = "trans";
  bool json = false;
  std::string plot;
  bool drop_duplicate_stamps = false;
};

inline void add_pair_arguments(CLI::App* sub, TrajPairOptions& o) {
  sub->add_option("REF", o.ref_file, "reference (ground-truth) trajectory file")->required();
  sub->add_option("EST", o.est_file, "estimated trajectory file")->required();
  sub->add_option("--ref-format", o.ref_format, "auto, kitti, tum or euroc (default: detect)");
  sub->add_option("--est-format", o.est_format, "auto, kitti, tum or euroc (default: detect)");
  sub->add_flag("--drop-duplicate-stamps", o.drop_duplicate_stamps,
                "keep only the first pose of each repeated timestamp (default: keep every pose, "
                "as evo does)");
}

inline void add_evaluation_options(CLI::App* sub, TrajPairOptions& o) {
  sub->add_option("--align", o.align,
                  "none, se3 (Umeyama), sim3 (with scale), scale (scale only, evo -s) or origin")
      ->capture_default_str();
  sub->add_option("--n-to-align", o.n_to_align,
                  "align on the first N associated poses only (default: all)")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            return value == "0" ? "must be 1 or more (leave it out to align on all poses)" : "";
          },
          ""));
  sub->add_option("--ref-times", o.ref_times, "KITTI reference: file of timestamps, one per pose");
  sub->add_option("--est-times", o.est_times, "KITTI estimate: file of timestamps, one per pose");
  sub->add_option("--max-diff", o.max_diff,
                  "max timestamp difference for association, seconds (default: evo 0.01, tum 0.02)")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            return !value.empty() && value.front() == '-'
                       ? "must be 0 or more seconds, got '" + value + "'"
                       : "";
          },
          ""));
  sub->add_option("--offset", o.offset, "seconds added to the estimate's timestamps")
      ->capture_default_str();
  sub->add_option("--assoc", o.assoc,
                  "timestamp association: evo (nearest per query) or tum (one-to-one greedy)")
      ->capture_default_str();
  sub->add_option("--relation", o.relation, "trans (metres) or angle_deg (rotation, degrees)")
      ->capture_default_str();
  sub->add_flag("--json", o.json, "print one JSON object instead of the table");
  sub->add_option(
      "--plot", o.plot,
      "write a top view of reference and aligned estimate coloured by error (.svg or .png)");
}

// A figure format is checked before any work, not after the table has been printed.
inline void check_plot_file(const std::string& plot) {
  if (plot.empty()) return;
  std::string ext = std::filesystem::path(plot).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".svg" && ext != ".png")
    throw InputError("--plot", 0,
                     "'" + plot + "': unknown plot format; name the file .svg or .png");
}

struct TrajPair {
  traj::Trajectory ref, est;
};

// `rotations`: keep KITTI rotation matrices as written, for evo's arithmetic on rotations;
// without them only positions are kept (rotations are still validated), which is all a
// translation error needs and a third less memory on million-pose files.
inline TrajPair read_pair(const TrajPairOptions& o, bool rotations) {
  traj::ReadOptions ref_options;
  ref_options.format = traj::parse_format(o.ref_format, "--ref-format");
  if (!o.ref_times.empty()) ref_options.times = o.ref_times;
  ref_options.keep_file_rotations = rotations;
  ref_options.positions_only = !rotations;
  ref_options.drop_duplicate_stamps = o.drop_duplicate_stamps;
  traj::ReadOptions est_options;
  est_options.format = traj::parse_format(o.est_format, "--est-format");
  if (!o.est_times.empty()) est_options.times = o.est_times;
  est_options.keep_file_rotations = rotations;
  est_options.positions_only = !rotations;
  est_options.drop_duplicate_stamps = o.drop_duplicate_stamps;
  // The two files parse in parallel: on large files reading is most of the run time.
  auto est = std::async(std::launch::async,
                        [&] { return traj::read_trajectory(o.est_file, est_options); });
  traj::Trajectory ref = traj::read_trajectory(o.ref_file, ref_options);
  return {std::move(ref), est.get()};
}

inline traj::AssociationOptions association_options(const TrajPairOptions& o) {
  traj::AssociationOptions a;
  a.method = traj::parse_association_method(o.assoc, "--assoc");
  a.max_diff = o.max_diff;
  a.offset = o.offset;
  return a;
}

// A small aligned table of the statistics, with a heading line.
inline std::string statistics_table(const std::string& heading, std::size_t n,
                                    const traj::ErrorStatistics& s, const traj::Alignment& a,
                                    const std::string& unit) {
  std::string out = heading + "\n";
  out += fmt::format("  {:<10} {}\n", "pairs", n);
  out += fmt::format("  {:<10} {}", "alignment", traj::to_string(a.type));
  if (a.type == traj::AlignmentType::sim3 || a.type == traj::AlignmentType::scale)
    out += fmt::format(" (scale {:.9f})", a.scale);
  out += "\n";
  const std::pair<const char*, double> rows[] = {
      {"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
      {"min", s.min},   {"max", s.max},   {"sse", s.sse}};
  for (const auto& [name, value] : rows)
    out += fmt::format("  {:<10} {:>14.6f} {}\n", name, value, unit);
  return out;
}

}  // namespace slamtune::cli
