// An ASL sequence's descriptors as `stvo --sequence` and every verb that opens a sequence read
// them: the left camera's sensor.yaml and data.csv (the input is the two files' texts, cut at
// the first line "---"), beside a fixed right camera of three 64x48 images. An input is read or
// rejected with InputError naming a line of the file it blames; an accepted sensor.yaml, written
// back by asl_camera_sensor_yaml, reads back equal.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "dataset/asl_sensor.hpp"
#include "dataset/asl_stamps.hpp"
#include "dataset/image_file.hpp"
#include "dataset/stereo_sequence.hpp"
#include "fuzz_support.hpp"

namespace {

using slamtune::InputError;
namespace fs = std::filesystem;

constexpr const char* kRightSensor =
    "T_BS:\n  cols: 4\n  rows: 4\n  data: [0.0, -1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.15, 0.0, 0.0, "
    "1.0, 0.01, 0.0, 0.0, 0.0, 1.0]\nrate_hz: 20\nresolution: [64, 48]\ncamera_model: "
    "pinhole\nintrinsics: [60.0, 60.0, 31.5, 23.5]\ndistortion_model: radial-tangential\n"
    "distortion_coefficients: [-0.05, 0.01, 0.0, 0.0]\n";

// The sequence folder with its images and right camera, made once.
const fs::path& sequence_folder() {
  static const fs::path folder = [] {
    const auto dir = slamtune::fuzz::scratch_dir() / "asl";
    const std::vector<std::uint8_t> pixels(64 * 48, 128);
    for (const char* camera : {"cam0", "cam1"}) {
      fs::create_directories(dir / "mav0" / camera / "data");
      for (const char* name : {"1000.png", "2000.png", "3000.png"})
        slamtune::dataset::write_gray_png(dir / "mav0" / camera / "data" / name, pixels.data(), 64,
                                          48, 64);
    }
    std::ofstream(dir / "mav0" / "cam1" / "sensor.yaml") << kRightSensor;
    std::ofstream(dir / "mav0" / "cam1" / "data.csv")
        << "#timestamp [ns],filename\n1000,1000.png\n2000,2000.png\n3000,3000.png\n";
    return dir;
  }();
  return folder;
}

bool same(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

void check_round_trip(const slamtune::dataset::AslCameraSensor& sensor) {
  const auto file = slamtune::fuzz::write_input(
      "round-trip-sensor.yaml", slamtune::dataset::asl_camera_sensor_yaml(sensor, "fuzz"));
  const auto again = slamtune::dataset::read_asl_camera_sensor(file);
  const auto& a = sensor.lens;
  const auto& b = again.lens;
  bool equal = sensor.width == again.width && sensor.height == again.height &&
               same(sensor.rate_hz, again.rate_hz) && a.model == b.model && same(a.fx, b.fx) &&
               same(a.fy, b.fy) && same(a.cx, b.cx) && same(a.cy, b.cy);
  for (std::size_t i = 0; i < 4; ++i) equal = equal && same(a.coefficients[i], b.coefficients[i]);
  // T_BS is re-orthonormalised on reading, so a second reading moves it by rounding only.
  equal = equal && (sensor.body_from_sensor.matrix() - again.body_from_sensor.matrix()).norm() <
                       1e-9 * (1.0 + sensor.body_from_sensor.translation().norm());
  if (!equal) slamtune::fuzz::violated("a sensor.yaml written back does not read back equal");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto [sensor, csv] = slamtune::fuzz::split_in_two(slamtune::fuzz::as_text(data, size));
  const auto& folder = sequence_folder();
  const auto sensor_file = slamtune::fuzz::write_input("asl/mav0/cam0/sensor.yaml", sensor);
  const auto csv_file = slamtune::fuzz::write_input("asl/mav0/cam0/data.csv", csv);
  try {
    const auto sequence = slamtune::dataset::open_stereo_sequence(folder);
    if (sequence.frame_count() == 0 || sequence.frame_count() > 3)
      slamtune::fuzz::violated(
          "an opened sequence has no pair or more pairs than the right camera");
  } catch (const InputError& e) {
    // The right camera's sensor.yaml is the harness's own, a file of known lines too.
    const auto right = (folder / "mav0" / "cam1" / "sensor.yaml").string();
    slamtune::fuzz::check_rejection(
        e, {{sensor_file.string(), sensor}, {csv_file.string(), csv}, {right, kRightSensor}});
  }
  try {
    check_round_trip(slamtune::dataset::read_asl_camera_sensor(sensor_file));
  } catch (const InputError& e) {
    slamtune::fuzz::check_rejection(e, sensor_file.string(), sensor);
  }
  try {
    (void)slamtune::dataset::read_asl_image_list(csv_file);
  } catch (const InputError& e) {
    slamtune::fuzz::check_rejection(e, csv_file.string(), csv);
  }
  return 0;
}
