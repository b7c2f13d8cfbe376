#pragma once
// Kalibr's camchain.yaml (cam0, cam1: camera_model, intrinsics, distortion_model,
// distortion_coeffs, resolution; cam1's T_cn_cnm1 = cam0 -> cam1; optional T_cam_imu) as the two
// cameras of an ASL folder. With T_cam_imu the body frame is the IMU's, else cam0's.

#include <filesystem>
#include <utility>

#include "dataset/asl_sensor.hpp"

namespace slamtune::bag {

// Throws InputError naming the file and line of a missing or malformed key.
std::pair<dataset::AslCameraSensor, dataset::AslCameraSensor> read_kalibr_camchain(
    const std::filesystem::path& file);

}  // namespace slamtune::bag
