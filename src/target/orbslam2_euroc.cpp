#include "target/orbslam2_euroc.hpp"

#include <fmt/format.h>

#include <fstream>
#include <set>
#include <sstream>

#include "core/input_error.hpp"
#include "dataset/asl_sensor.hpp"
#include "dataset/asl_sequence.hpp"

namespace slamtune::target {
namespace {

// Keys whose value comes from the sequence, never from the template.
const std::set<std::string>& calibration_keys() {
  static const std::set<std::string> keys{
      "Camera.fx",     "Camera.fy",  "Camera.cx", "Camera.cy",   "Camera.k1",
      "Camera.k2",     "Camera.p1",  "Camera.p2", "Camera.k3",   "Camera.width",
      "Camera.height", "Camera.fps", "Camera.bf", "LEFT.height", "LEFT.width",
      "LEFT.D",        "LEFT.K",     "LEFT.R",    "LEFT.P",      "RIGHT.height",
      "RIGHT.width",   "RIGHT.D",    "RIGHT.K",   "RIGHT.R",     "RIGHT.P"};
  return keys;
}

std::string key_of(const std::string& line) {
  const auto colon = line.find(':');
  if (colon == std::string::npos || line.empty() || line[0] == ' ' || line[0] == '#') return {};
  std::string key = line.substr(0, colon);
  while (!key.empty() && key.back() == ' ') key.pop_back();
  return key;
}

std::string number(double v) {
  return fmt::format("{}", v);
}

template <int Rows, int Cols>
std::string matrix(const std::string& key, const cv::Matx<double, Rows, Cols>& m) {
  std::string data;
  for (int r = 0; r < Rows; ++r)
    for (int c = 0; c < Cols; ++c) data += (data.empty() ? "" : ", ") + number(m(r, c));
  return fmt::format("{}: !!opencv-matrix\n   rows: {}\n   cols: {}\n   dt: d\n   data: [{}]\n",
                     key, Rows, Cols, data);
}

std::string camera_block(const std::string& side, const dataset::AslCameraSensor& sensor,
                         const cv::Matx33d& rotation, const cv::Matx34d& projection) {
  const auto& lens = sensor.lens;
  const cv::Matx33d k(lens.fx, 0.0, lens.cx, 0.0, lens.fy, lens.cy, 0.0, 0.0, 1.0);
  // OpenCV's five radial-tangential coefficients k1 k2 p1 p2 k3 (k3 = 0 in sensor.yaml's four).
  const cv::Matx<double, 1, 5> d(lens.coefficients[0], lens.coefficients[1], lens.coefficients[2],
                                 lens.coefficients[3], 0.0);
  return fmt::format("{}.height: {}\n{}.width: {}\n", side, sensor.height, side, sensor.width) +
         matrix(side + ".D", d) + matrix(side + ".K", k) + matrix(side + ".R", rotation) +
         matrix(side + ".P", projection);
}

}  // namespace

std::string orbslam2_euroc_settings(const std::string& patched_template,
                                    const dataset::StereoSequence& sequence) {
  if (!sequence.rectifier)
    throw InputError(sequence.path.string(), 0,
                     "stereo_euroc needs an ASL sequence (mav0/cam0, mav0/cam1 with sensor.yaml)");
  const auto root = dataset::asl_root(sequence.path);
  const auto left = dataset::read_asl_camera_sensor(root / "cam0" / "sensor.yaml");
  const auto right = dataset::read_asl_camera_sensor(root / "cam1" / "sensor.yaml");
  if (left.lens.model == dataset::DistortionModel::equidistant)
    throw InputError(left.file.string(), 0,
                     "ORB-SLAM2's stereo_euroc rectifies with the radial-tangential model only; "
                     "an equidistant (fisheye) sequence such as TUM-VI needs stvo or a command "
                     "target");
  const auto& r = *sequence.rectifier;
  const auto& c = sequence.calibration;

  // The template without its calibration (a matrix key takes its indented lines along).
  std::istringstream in(patched_template);
  std::ostringstream out;
  std::string line;
  bool skipping = false;
  while (std::getline(in, line)) {
    if (skipping && !line.empty() && (line[0] == ' ' || line[0] == '\t')) continue;
    skipping = calibration_keys().count(key_of(line)) > 0;
    if (!skipping) out << line << '\n';
  }
  out << "\n# Calibration of " << sequence.path.string()
      << " (slamtune: from its sensor.yaml files, rectified by cv::stereoRectify)\n";
  out << "Camera.fx: " << number(c.fx) << "\nCamera.fy: " << number(c.fy)
      << "\nCamera.cx: " << number(c.cx) << "\nCamera.cy: " << number(c.cy) << "\n";
  out << "Camera.k1: 0.0\nCamera.k2: 0.0\nCamera.p1: 0.0\nCamera.p2: 0.0\n";
  out << "Camera.width: " << c.width << "\nCamera.height: " << c.height << "\n";
  out << "Camera.fps: " << number(left.rate_hz) << "\n";
  out << "Camera.bf: " << number(c.bf()) << "\n\n";
  out << camera_block("LEFT", left, r.left_rotation(), r.left_projection()) << "\n";
  out << camera_block("RIGHT", right, r.right_rotation(), r.right_projection());
  return out.str();
}

EurocView make_euroc_view(const dataset::StereoSequence& sequence,
                          const std::filesystem::path& workdir) {
  EurocView view{workdir / "sequence" / "cam0", workdir / "sequence" / "cam1",
                 workdir / "sequence" / "times.txt"};
  std::filesystem::remove_all(workdir / "sequence");
  std::filesystem::create_directories(view.left);
  std::filesystem::create_directories(view.right);
  std::ofstream times(view.times);
  for (std::size_t i = 0; i < sequence.frame_count(); ++i) {
    const std::string name = std::to_string(sequence.stamps_ns[i]) + ".png";
    std::filesystem::create_symlink(std::filesystem::absolute(sequence.left_images[i]),
                                    view.left / name);
    std::filesystem::create_symlink(std::filesystem::absolute(sequence.right_images[i]),
                                    view.right / name);
    times << sequence.stamps_ns[i] << '\n';
  }
  times.flush();
  if (!times) throw InputError(view.times.string(), 0, "cannot write the times file of the run");
  return view;
}

}  // namespace slamtune::target
