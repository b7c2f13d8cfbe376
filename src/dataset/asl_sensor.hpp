#pragma once
// A camera's `sensor.yaml` in the ASL dataset format (EuRoC MAV, TUM-VI, Kalibr's exports):
//   T_BS: {cols: 4, rows: 4, data: [16 numbers, row-major]}   camera (sensor) to body (IMU)
//   rate_hz: 20
//   resolution: [752, 480]
//   camera_model: pinhole
//   intrinsics: [fu, fv, cu, cv]
//   distortion_model: radial-tangential | equidistant | none
//   distortion_coefficients: [4 numbers]

#include <Eigen/Geometry>
#include <filesystem>
#include <string>

#include "dataset/camera_lens.hpp"

namespace slamtune::dataset {

struct AslCameraSensor {
  std::filesystem::path file;
  CameraLens lens;
  int width = 0;
  int height = 0;
  double rate_hz = 0.0;
  Eigen::Isometry3d body_from_sensor = Eigen::Isometry3d::Identity();  // T_BS: p_B = T_BS p_S
  std::size_t resolution_line = 0;  // for messages about the image size
};

// Throws InputError naming the file and the line of a missing (the file's first line) or
// malformed key, an unknown camera or distortion model, a T_BS whose rotation is not one.
AslCameraSensor read_asl_camera_sensor(const std::filesystem::path& file);

// The sensor.yaml text of a camera (what synth and `dataset from-bag` write).
std::string asl_camera_sensor_yaml(const AslCameraSensor& sensor, const std::string& comment);

}  // namespace slamtune::dataset
