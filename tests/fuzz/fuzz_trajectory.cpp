// The trajectory readers (KITTI, TUM, EuRoC CSV, and format detection), as `slamtune ape` and
// every scored run read an estimate. What must hold:
// - an input is read or rejected with InputError naming a line it has;
// - what was read, written as TUM (with stamps) or KITTI, reads back equal: stamps and positions
//   exactly (both writers print the shortest text that round-trips), rotations to 1e-9.
#include <cmath>
#include <cstdint>

#include "fuzz_support.hpp"
#include "traj/trajectory_io.hpp"

namespace {

using slamtune::InputError;
using slamtune::fuzz::violated;
using namespace slamtune::traj;

void expect_same_poses(const Trajectory& a, const Trajectory& b, const char* how) {
  if (a.size() != b.size()) violated(std::string(how) + ": the pose count changed");
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.positions[i] != b.positions[i] && !(a.positions[i].hasNaN() && b.positions[i].hasNaN()))
      violated(std::string(how) + ": a position changed");
    const double angle = a.orientations[i].angularDistance(b.orientations[i]);
    if (!(angle < 1e-9)) violated(std::string(how) + ": a rotation changed");
  }
}

void round_trip(const Trajectory& read) {
  if (read.empty() || !read.has_orientations()) return;
  if (read.has_stamps()) {
    const auto tum = slamtune::fuzz::scratch_dir() / "round-trip.tum";
    write_tum(read, tum);
    const auto back = read_trajectory(tum, TrajectoryFormat::tum, {}, [](const std::string&) {});
    if (back.stamps != read.stamps) violated("TUM round trip: the stamps changed");
    expect_same_poses(read, back, "TUM round trip");
  }
  const auto kitti = slamtune::fuzz::scratch_dir() / "round-trip.kitti";
  write_kitti(read, kitti);
  expect_same_poses(read,
                    read_trajectory(kitti, TrajectoryFormat::kitti, {}, [](const std::string&) {}),
                    "KITTI round trip");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto text = slamtune::fuzz::as_text(data, size);
  const auto file = slamtune::fuzz::write_input("estimate.txt", text);
  for (const auto format : {TrajectoryFormat::automatic, TrajectoryFormat::kitti,
                            TrajectoryFormat::tum, TrajectoryFormat::euroc}) {
    ReadOptions options;
    options.format = format;
    options.warn = [](const std::string&) {};
    try {
      round_trip(read_trajectory(file, options));
    } catch (const InputError& e) {
      slamtune::fuzz::check_rejection(e, file.string(), text);
    }
  }
  return 0;
}
