// Speed of slamtune synth at KITTI size (1241x376) on one core: stereo pairs per second for
// ray casting alone (with anti-aliasing and sensor model) and end to end (including PNG files),
// plus the one-off cost of building the street and its textures. Usage:
//   synth_speed [frames=100] [kitti|small] [straight|curves|loop] [edge_samples=4] [out_dir]
//   (--help)
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>

#include "synth/ray_caster.hpp"
#include "synth/sensor_model.hpp"
#include "synth/sequence_generator.hpp"
#include "synth/street_layout.hpp"
#include "synth/vehicle_trajectory.hpp"

namespace {

// CPU time of this thread: robust against other processes sharing the machine.
double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace slamtune::synth;
  CLI::App app{
      "Speed of slamtune synth on one core: stereo pairs per second for ray casting alone and "
      "end to end (PNG files included), plus the one-off cost of the street and its textures.",
      "synth_speed"};
  int frames = 100;
  std::string preset = "kitti";
  std::string trajectory_name = "curves";
  int edge_samples = 4;
  std::string out = (std::filesystem::temp_directory_path() / "slamtune-synth-speed").string();
  app.add_option("frames", frames, "stereo pairs rendered (a loop needs at least 60)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  app.add_option("preset", preset, "camera: kitti (1241x376) or small (640x192)")
      ->capture_default_str()
      ->check(CLI::IsMember({"kitti", "small"}));
  app.add_option("trajectory", trajectory_name, "vehicle trajectory")
      ->capture_default_str()
      ->check(CLI::IsMember({"straight", "curves", "loop"}));
  app.add_option("edge_samples", edge_samples, "anti-aliasing samples at geometric edges (1 = off)")
      ->capture_default_str()
      ->check(CLI::Range(1, 16));
  app.add_option("out_dir", out,
                 "folder the end-to-end sequence is written to (its files are overwritten)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    const TrajectoryKind kind = trajectory_kind_from_string(trajectory_name);
    SynthOptions options;
    options.preset = preset;
    options.frames = frames;
    options.trajectory = kind;
    options.edge_samples = edge_samples;
    validate(options);  // before any rendering: e.g. a loop of fewer than 60 frames

    const StereoRig rig = rig_from_preset(preset);
    double cpu0 = thread_seconds();
    const VehicleTrajectory trajectory(kind, frames, 1);
    LayoutOptions layout;
    layout.texture_size = preset == "small" ? 512 : 1024;
    const StreetWorld world = build_street_world(trajectory.path(), layout);
    const double setup_cpu = thread_seconds() - cpu0;

    const RayCaster caster(world, rig, RenderSettings{edge_samples, 1});
    const SensorModel sensor(rig, 1.0, 0.0, 1);
    std::vector<float> radiance;
    std::vector<std::uint8_t> pixels;
    Eigen::Isometry3d to_right = Eigen::Isometry3d::Identity();
    to_right.translation().x() = rig.baseline;
    cpu0 = thread_seconds();
    double wall0 = wall_seconds();
    for (int f = 0; f < frames; ++f) {
      const Eigen::Isometry3d left = trajectory.camera_to_world(trajectory.frame_time(f));
      caster.render(left, radiance);
      sensor.expose(radiance, trajectory.frame_time(f), f, 0, pixels);
      caster.render(left * to_right, radiance);
      sensor.expose(radiance, trajectory.frame_time(f), f, 1, pixels);
    }
    const double render_cpu = thread_seconds() - cpu0;
    const double render_wall = wall_seconds() - wall0;

    cpu0 = thread_seconds();
    wall0 = wall_seconds();
    const SequenceSummary summary = generate_sequence(options, out);
    const double total_cpu = thread_seconds() - cpu0;
    const double total_wall = wall_seconds() - wall0;

    std::printf("synth_speed: %d stereo pairs %dx%d, trajectory %s, edge samples %d, %d objects\n",
                frames, rig.width, rig.height, to_string(kind).c_str(), edge_samples,
                summary.primitives);
    std::printf("  street + textures setup  : %.2f s CPU (once per sequence)\n", setup_cpu);
    std::printf(
        "  ray casting + sensor     : %.2f pairs/s (CPU time, one core)  %.2f pairs/s wall\n",
        frames / render_cpu, frames / render_wall);
    std::printf(
        "  end to end incl. PNG     : %.2f pairs/s (CPU time, one core)  %.2f pairs/s wall\n",
        frames / (total_cpu - setup_cpu), frames / total_wall);
    std::printf("  end to end incl. setup   : %.2f s CPU for the whole sequence\n", total_cpu);
    std::printf("  of which PNG writing     : %.2f s wall\n", summary.seconds_write);
  } catch (const std::exception& e) {  // e.g. an out_dir that cannot be written
    std::fprintf(stderr, "synth_speed: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
