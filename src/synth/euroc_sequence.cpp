#include "synth/euroc_sequence.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "core/input_error.hpp"
#include "dataset/image_file.hpp"
#include "synth/lens_render.hpp"
#include "synth/output_folder.hpp"
#include "synth/photo_textures.hpp"
#include "synth/ray_caster.hpp"
#include "synth/sensor_model.hpp"
#include "synth/street_layout.hpp"
#include "synth/vehicle_trajectory.hpp"

namespace slamtune::synth {
namespace {

constexpr std::int64_t kFrameStepNs = 50'000'000;       // 20 Hz
constexpr std::int64_t kGroundTruthStepNs = 5'000'000;  // 200 Hz
constexpr int kGroundTruthPerFrame = 10;

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out)
    throw InputError(file.string(), 0,
                     "cannot write into the --out folder: choose a writable path");
}

// The body (IMU) frame of a car: x forward, y left, z up. Camera 0 looks forward (its z is the
// body's x), a little down (3 degrees), from 0.2 m ahead, 0.1 m right and 0.3 m above the body
// origin.
Eigen::Isometry3d body_from_left_camera() {
  Eigen::Matrix3d axes;
  axes.col(0) = Eigen::Vector3d(0, -1, 0);  // camera x (right) = body -y
  axes.col(1) = Eigen::Vector3d(0, 0, -1);  // camera y (down) = body -z
  axes.col(2) = Eigen::Vector3d(1, 0, 0);   // camera z (forward) = body x
  constexpr double kDeg = std::numbers::pi / 180.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(3.0 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix() * axes;
  t.translation() = Eigen::Vector3d(0.2, -0.1, 0.3);
  return t;
}

// The right camera in the left camera's frame: 0.5 m to the right (a street needs a wider
// baseline than EuRoC's 0.11 m room), a few millimetres off, turned by about half a degree, so
// the pair needs rectification.
Eigen::Isometry3d left_from_right_camera() {
  constexpr double kDeg = std::numbers::pi / 180.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(0.4 * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(-0.3 * kDeg, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(0.2 * kDeg, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(0.5, 0.004, -0.003);
  return t;
}

// The street world (x right, y down, z forward at the start) seen as a z-up world.
Eigen::Isometry3d z_up_from_street() {
  Eigen::Matrix3d r;
  r << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  return t;
}

std::string number(double v) {
  return fmt::format("{}", v);  // the shortest text that reads back as the same double
}

StereoRig output_rig(const dataset::AslCameraSensor& sensor) {
  StereoRig rig;
  rig.width = sensor.width;
  rig.height = sensor.height;
  rig.fx = sensor.lens.fx;
  rig.fy = sensor.lens.fy;
  rig.cx = sensor.lens.cx;
  rig.cy = sensor.lens.cy;
  return rig;
}

}  // namespace

EurocRig euroc_rig(const std::string& preset, dataset::DistortionModel model) {
  // EuRoC's cameras (MT9V034, 752x480); the small preset halves them. A distorting lens gets a
  // longer focal length, so that each model rectifies (alpha 0) to about the same pinhole camera
  // as the undistorted one (fx ~ 466 at 752x480): the three models then see the same view, and
  // comparing them measures the lens and its rectification, not a change of field of view.
  const double focal_scale = model == dataset::DistortionModel::radial_tangential ? 1.0698
                             : model == dataset::DistortionModel::equidistant     ? 1.1063
                                                                                  : 1.0;
  const double scale = preset == "small" ? 0.5 : 1.0;
  EurocRig rig;
  const auto camera = [&](double fx, double fy, double cx, double cy) {
    dataset::AslCameraSensor s;
    s.width = static_cast<int>(std::lround(752 * scale));
    s.height = static_cast<int>(std::lround(480 * scale));
    s.rate_hz = kEurocCameraRate;
    s.lens.fx = fx * focal_scale * scale;
    s.lens.fy = fy * focal_scale * scale;
    s.lens.cx = (cx + 0.5) * scale - 0.5;
    s.lens.cy = (cy + 0.5) * scale - 0.5;
    s.lens.model = model;
    return s;
  };
  rig.left = camera(458.654, 457.296, 367.215, 248.375);
  rig.right = camera(457.587, 456.134, 379.999, 255.238);
  if (model == dataset::DistortionModel::radial_tangential) {
    rig.left.lens.coefficients = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
    rig.right.lens.coefficients = {-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05};
  } else if (model == dataset::DistortionModel::equidistant) {
    rig.left.lens.coefficients = {0.0034823894, 0.0007150348, -0.0020532361, 0.0002029367};
    rig.right.lens.coefficients = {0.0034003170, 0.0010020114, -0.0023180730, 0.0002914280};
  }
  rig.left.body_from_sensor = body_from_left_camera();
  rig.right.body_from_sensor = body_from_left_camera() * left_from_right_camera();
  return rig;
}

SequenceSummary generate_euroc_sequence(const SynthOptions& options,
                                        const std::filesystem::path& out_dir,
                                        const ProgressCallback& progress) {
  const auto start = Clock::now();
  const EurocRig rig = euroc_rig(options.preset, options.camera_model);
  const std::filesystem::path mav0 = out_dir / "mav0";
  const std::filesystem::path truth_dir = mav0 / "state_groundtruth_estimate0";
  for (const auto& dir : {out_dir, mav0, mav0 / "cam0" / "data", mav0 / "cam1" / "data", truth_dir})
    make_folder(dir);
  // Text files first: an unwritable folder fails before any rendering time is spent.
  StereoRig summary_rig = output_rig(rig.left);
  summary_rig.baseline = left_from_right_camera().translation().norm();
  std::string yaml = options_yaml(options, summary_rig);
  yaml += "layout: euroc  # frames at 20 Hz (frame_rate above is the kitti layout's)\n";
  yaml += "camera_model: " + dataset::to_string(options.camera_model) + "\n";
  write_text(out_dir / "synth.yaml", yaml);
  write_text(mav0 / "cam0" / "sensor.yaml",
             dataset::asl_camera_sensor_yaml(rig.left, "slamtune synth left camera"));
  write_text(mav0 / "cam1" / "sensor.yaml",
             dataset::asl_camera_sensor_yaml(rig.right, "slamtune synth right camera"));

  // The street is laid out for the 10 Hz trajectory covering the same time span.
  const int frames_10hz = options.frames / 2 + 1;
  const VehicleTrajectory trajectory(options.trajectory, frames_10hz, options.seed);
  LayoutOptions layout;
  layout.seed = options.seed;
  layout.texture_size = options.preset == "small" ? 512 : 1024;
  if (!options.textures_dir.empty()) layout.photos = load_photo_textures(options.textures_dir);
  const StreetWorld world = build_street_world(trajectory.path(), std::move(layout));
  const LensResampler left_lens(rig.left.lens, rig.left.width, rig.left.height);
  const LensResampler right_lens(rig.right.lens, rig.right.width, rig.right.height);
  const RenderSettings render{options.edge_samples, options.threads};
  const RayCaster left_caster(world, left_lens.pinhole(), render);
  const RayCaster right_caster(world, right_lens.pinhole(), render);
  const SensorModel sensor(output_rig(rig.left), options.noise_sigma, options.exposure_drift,
                           options.seed, options.photon_transfer);
  const Eigen::Isometry3d left_from_right = left_from_right_camera();

  SequenceSummary summary;
  summary.rig = summary_rig;
  summary.frames = options.frames;
  summary.primitives = static_cast<int>(world.primitives.size());
  const double duration = (options.frames - 1) / kEurocCameraRate;
  summary.path_length = trajectory.distance_at(duration);

  std::ofstream left_csv(mav0 / "cam0" / "data.csv", std::ios::binary | std::ios::trunc);
  std::ofstream right_csv(mav0 / "cam1" / "data.csv", std::ios::binary | std::ios::trunc);
  left_csv << "#timestamp [ns],filename\n";
  right_csv << "#timestamp [ns],filename\n";
  std::vector<float> wide, accumulated, radiance;
  std::vector<std::uint8_t> pixels;
  for (int frame = 0; frame < options.frames; ++frame) {
    const double time = frame / kEurocCameraRate;
    const std::int64_t stamp = kEurocFirstStamp + frame * kFrameStepNs;
    const std::string name = std::to_string(stamp) + ".png";
    for (int camera = 0; camera < 2; ++camera) {
      const auto render_start = Clock::now();
      const RayCaster& caster = camera == 0 ? left_caster : right_caster;
      const auto pose_at = [&](double t) {
        const Eigen::Isometry3d left = trajectory.camera_to_world(t);
        return camera == 0 ? left : Eigen::Isometry3d(left * left_from_right);
      };
      if (options.motion_blur) {
        constexpr int kSubframes = 4;
        constexpr double kExposure = 0.02;
        for (int k = 0; k < kSubframes; ++k) {
          caster.render(pose_at(time + ((k + 0.5) / kSubframes - 0.5) * kExposure), wide);
          if (k == 0) accumulated.assign(wide.size(), 0.0f);
          for (std::size_t i = 0; i < wide.size(); ++i) accumulated[i] += wide[i] / kSubframes;
        }
        wide.swap(accumulated);
      } else {
        caster.render(pose_at(time), wide);
      }
      (camera == 0 ? left_lens : right_lens).resample(wide, radiance);
      sensor.expose(radiance, time, frame, camera, pixels);
      summary.seconds_render += seconds_since(render_start);
      const auto write_start = Clock::now();
      const auto& s = camera == 0 ? rig.left : rig.right;
      dataset::write_gray_png(mav0 / (camera == 0 ? "cam0" : "cam1") / "data" / name, pixels.data(),
                              s.width, s.height, static_cast<std::size_t>(s.width));
      summary.seconds_write += seconds_since(write_start);
    }
    // The data.csv lines after the images, so a listed image always exists.
    left_csv << stamp << ',' << name << '\n';
    right_csv << stamp << ',' << name << '\n';
    if (progress) progress(frame, options.frames);
  }
  left_csv.flush();
  right_csv.flush();
  if (!left_csv || !right_csv)
    throw InputError((mav0 / "cam0" / "data.csv").string(), 0, "cannot write the image lists");

  // Ground truth: the body's pose in a z-up world, EuRoC's 17 columns (velocity by central
  // difference, biases zero as the rig has no IMU errors).
  const Eigen::Isometry3d z_up = z_up_from_street();
  const Eigen::Isometry3d sensor_to_body_inverse = rig.left.body_from_sensor.inverse();
  const auto body_at = [&](double t) {
    return Eigen::Isometry3d(z_up * trajectory.camera_to_world(t) * sensor_to_body_inverse);
  };
  std::ofstream truth(truth_dir / "data.csv", std::ios::binary | std::ios::trunc);
  truth << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
           "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x "
           "[rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], "
           "b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";
  const int truth_poses = (options.frames - 1) * kGroundTruthPerFrame + 1;
  for (int k = 0; k < truth_poses; ++k) {
    const double t = k / kEurocGroundTruthRate;
    const Eigen::Isometry3d pose = body_at(t);
    const Eigen::Quaterniond q(pose.linear());
    constexpr double kDt = 1e-3;
    const Eigen::Vector3d velocity =
        (body_at(t + kDt).translation() - body_at(t - kDt).translation()) / (2.0 * kDt);
    const Eigen::Vector3d& p = pose.translation();
    truth << kEurocFirstStamp + k * kGroundTruthStepNs << ',' << number(p.x()) << ','
          << number(p.y()) << ',' << number(p.z()) << ',' << number(q.w()) << ',' << number(q.x())
          << ',' << number(q.y()) << ',' << number(q.z()) << ',' << number(velocity.x()) << ','
          << number(velocity.y()) << ',' << number(velocity.z()) << ",0,0,0,0,0,0\n";
  }
  truth.flush();
  if (!truth)
    throw InputError((truth_dir / "data.csv").string(), 0, "cannot write the ground truth");
  summary.seconds_total = seconds_since(start);
  return summary;
}

}  // namespace slamtune::synth
