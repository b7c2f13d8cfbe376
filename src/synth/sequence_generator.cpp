#include "synth/sequence_generator.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/input_error.hpp"
#include "dataset/image_file.hpp"
#include "synth/euroc_sequence.hpp"
#include "synth/kitti_files.hpp"
#include "synth/output_folder.hpp"
#include "synth/photo_textures.hpp"
#include "synth/ray_caster.hpp"
#include "synth/sensor_model.hpp"
#include "synth/street_layout.hpp"
#include "synth/vehicle_trajectory.hpp"
#include "traj/trajectory.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::synth {
namespace {

constexpr double kMotionBlurExposure = 0.02;  // seconds the shutter is open with --motion-blur
constexpr int kMotionBlurSubframes = 4;

void write_png(const std::filesystem::path& file, const StereoRig& rig,
               const std::vector<std::uint8_t>& pixels) {
  // 8-bit grey like KITTI's images; fast, deterministic encoding (see dataset/image_file.hpp).
  dataset::write_gray_png(file, pixels.data(), rig.width, rig.height,
                          static_cast<std::size_t>(rig.width));
}

std::string yaml_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string options_yaml(const SynthOptions& options, const StereoRig& rig) {
  std::ostringstream y;
  char buffer[64];
  const auto number = [&](double v) {
    std::snprintf(buffer, sizeof buffer, "%.17g", v);
    return std::string(buffer);
  };
  y << "# slamtune synth: the options this sequence was generated with. The same options give\n"
       "# byte-identical images and poses.\n";
  y << "generator: slamtune synth\n";
  y << "preset: " << options.preset << "\n";
  y << "frames: " << options.frames << "\n";
  y << "trajectory: " << to_string(options.trajectory) << "\n";
  y << "seed: " << options.seed << "\n";
  y << "textures: " << yaml_quote(options.textures_dir.string()) << "\n";
  y << "noise: " << number(options.noise_sigma) << "\n";
  y << "exposure_drift: " << number(options.exposure_drift) << "\n";
  y << "motion_blur: " << (options.motion_blur ? "true" : "false") << "\n";
  if (options.photon_transfer) {
    const PhotonTransfer& p = *options.photon_transfer;
    y << "low_light:  # grey = gain * (Poisson(light * K * v) + Normal(0, read_noise)) / K\n";
    y << "  light: " << number(p.light) << "\n";
    y << "  electrons_per_level: " << number(p.electrons_per_level) << "\n";
    y << "  read_noise_electrons: " << number(p.read_noise) << "\n";
    y << "  gain: " << number(p.gain) << "\n";
  }
  y << "edge_samples: " << options.edge_samples << "\n";
  y << "threads: " << options.threads << "  # does not change the output\n";
  y << "frame_rate: " << number(kFrameRate) << "\n";
  y << "camera:\n";
  y << "  width: " << rig.width << "\n  height: " << rig.height << "\n";
  y << "  fx: " << number(rig.fx) << "\n  fy: " << number(rig.fy) << "\n";
  y << "  cx: " << number(rig.cx) << "\n  cy: " << number(rig.cy) << "\n";
  y << "  baseline: " << number(rig.baseline) << "\n";
  y << "  height_above_road: " << number(kCameraHeight) << "\n";
  return y.str();
}

SequenceSummary generate_sequence(const SynthOptions& options, const std::filesystem::path& out_dir,
                                  const ProgressCallback& progress) {
  validate(options);
  if (options.layout == SynthLayout::euroc)
    return generate_euroc_sequence(options, out_dir, progress);
  const auto start = Clock::now();
  const StereoRig rig = rig_from_preset(options.preset);
  make_folder(out_dir);
  make_folder(out_dir / "image_0");
  make_folder(out_dir / "image_1");
  // Text files first: an unwritable folder fails before any rendering time is spent.
  {
    std::ofstream out(out_dir / "synth.yaml", std::ios::binary | std::ios::trunc);
    out << options_yaml(options, rig);
    out.flush();
    if (!out)
      throw InputError((out_dir / "synth.yaml").string(), 0,
                       "cannot write into the --out folder: choose a writable path");
  }
  write_kitti_calib(out_dir / "calib.txt", rig);

  const VehicleTrajectory trajectory(options.trajectory, options.frames, options.seed);
  LayoutOptions layout;
  layout.seed = options.seed;
  layout.texture_size = options.preset == "small" ? 512 : 1024;
  if (!options.textures_dir.empty()) layout.photos = load_photo_textures(options.textures_dir);
  const StreetWorld world = build_street_world(trajectory.path(), std::move(layout));
  const RayCaster caster(world, rig, RenderSettings{options.edge_samples, options.threads});
  const SensorModel sensor(rig, options.noise_sigma, options.exposure_drift, options.seed,
                           options.photon_transfer);

  SequenceSummary summary;
  summary.rig = rig;
  summary.frames = options.frames;
  summary.path_length = trajectory.distance_at(trajectory.duration());
  summary.primitives = static_cast<int>(world.primitives.size());

  std::vector<double> times;
  traj::Trajectory poses;
  std::vector<float> radiance, accumulated;
  std::vector<std::uint8_t> pixels;
  Eigen::Isometry3d left_to_right = Eigen::Isometry3d::Identity();
  left_to_right.translation() = Eigen::Vector3d(rig.baseline, 0.0, 0.0);  // right cam in left frame
  char name[32];
  for (int frame = 0; frame < options.frames; ++frame) {
    const double time = trajectory.frame_time(frame);
    times.push_back(time);
    poses.push_back(trajectory.relative_pose(frame));
    std::snprintf(name, sizeof name, "%06d.png", frame);
    for (int camera = 0; camera < 2; ++camera) {
      const auto render_start = Clock::now();
      const auto pose_at = [&](double t) {
        const Eigen::Isometry3d left = trajectory.camera_to_world(t);
        return camera == 0 ? left : Eigen::Isometry3d(left * left_to_right);
      };
      if (options.motion_blur) {
        // The shutter is centred on the frame time, so the ground-truth pose is the mean pose.
        accumulated.assign(static_cast<std::size_t>(rig.width) * rig.height, 0.0f);
        for (int k = 0; k < kMotionBlurSubframes; ++k) {
          const double offset = ((k + 0.5) / kMotionBlurSubframes - 0.5) * kMotionBlurExposure;
          caster.render(pose_at(time + offset), radiance);
          for (std::size_t i = 0; i < radiance.size(); ++i) accumulated[i] += radiance[i];
        }
        for (float& v : accumulated) v /= static_cast<float>(kMotionBlurSubframes);
        radiance.swap(accumulated);
      } else {
        caster.render(pose_at(time), radiance);
      }
      sensor.expose(radiance, time, frame, camera, pixels);
      summary.seconds_render += seconds_since(render_start);
      const auto write_start = Clock::now();
      write_png(out_dir / (camera == 0 ? "image_0" : "image_1") / name, rig, pixels);
      summary.seconds_write += seconds_since(write_start);
    }
    if (progress) progress(frame, options.frames);
  }
  write_kitti_times(out_dir / "times.txt", times);
  traj::write_kitti(poses, out_dir / "poses.txt");
  summary.seconds_total = seconds_since(start);
  return summary;
}

}  // namespace slamtune::synth
