#include "dataset/asl_sensor.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "core/input_error.hpp"
#include "core/input_lines.hpp"

namespace slamtune::dataset {
namespace {

std::size_t line_of(const YAML::Node& node) {
  return node.Mark().line >= 0 ? static_cast<std::size_t>(node.Mark().line) + 1 : 1;
}

class SensorFile {
 public:
  SensorFile(std::filesystem::path file, YAML::Node root)
      : file_(std::move(file)), root_(std::move(root)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    throw InputError(file_.string(), node ? line_of(node) : 1, what);
  }

  YAML::Node require(const YAML::Node& map, const std::string& key,
                     const std::string& example) const {
    const YAML::Node node = map[key];
    if (!node)
      throw InputError(file_.string(), line_of(map),
                       fmt::format("no key '{}': add it, e.g. '{}: {}'", key, key, example));
    return node;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, fmt::format("'{}' must be a number", key));
    try {
      const double value = node.as<double>();
      if (!std::isfinite(value)) fail(node, fmt::format("'{}' must be a finite number", key));
      return value;
    } catch (const YAML::Exception&) {
      fail(node, fmt::format("'{}' must be a number, not '{}'", key, node.Scalar()));
    }
  }

  std::vector<double> numbers(const YAML::Node& node, const std::string& key,
                              std::size_t count) const {
    if (!node.IsSequence() || node.size() != count)
      fail(node, fmt::format("'{}' must be a list of {} numbers", key, count));
    std::vector<double> values;
    for (const auto& item : node) values.push_back(number(item, key));
    return values;
  }

  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, fmt::format("'{}' must be a name", key));
    return node.Scalar();
  }

  const YAML::Node& root() const { return root_; }

 private:
  std::filesystem::path file_;
  YAML::Node root_;
};

std::string number_text(double v) {
  return fmt::format("{}", v);  // the shortest text that reads back as the same double
}

// read_asl_camera_sensor without its last guard (below).
AslCameraSensor read_sensor_file(const std::filesystem::path& file) {
  if (!std::filesystem::is_regular_file(file))
    throw InputError(file.string(), 0, "the camera's sensor.yaml does not exist");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(),
                     e.mark.line >= 0 ? static_cast<std::size_t>(e.mark.line) + 1 : 1,
                     "not valid YAML: " + e.msg);
  }
  if (!root.IsMap())
    throw InputError(file.string(), 1, "a sensor.yaml must be a map of keys (T_BS, intrinsics...)");
  const SensorFile f(file, root);
  AslCameraSensor sensor;
  sensor.file = file;

  const YAML::Node t_bs = f.require(root, "T_BS", "{cols: 4, rows: 4, data: [16 numbers]}");
  if (!t_bs.IsMap()) f.fail(t_bs, "'T_BS' must be a map with cols: 4, rows: 4, data: [16 numbers]");
  for (const char* dim : {"cols", "rows"}) {
    const YAML::Node n = f.require(t_bs, dim, "4");
    if (f.number(n, dim) != 4.0) f.fail(n, fmt::format("T_BS {} must be 4", dim));
  }
  const YAML::Node data = f.require(t_bs, "data", "[16 numbers, row-major]");
  const auto m = f.numbers(data, "T_BS data", 16);
  Eigen::Matrix4d matrix;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) matrix(r, c) = m[static_cast<std::size_t>(4 * r + c)];
  const Eigen::Matrix3d rotation = matrix.topLeftCorner<3, 3>();
  if ((rotation * rotation.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-4 ||
      std::abs(rotation.determinant() - 1.0) > 1e-4 ||
      (matrix.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    f.fail(data,
           "T_BS is not a rigid transform: its 3x3 part must be a rotation and its last row "
           "0 0 0 1");
  // Re-orthonormalise: the files carry 9-12 digits.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(rotation, Eigen::ComputeFullU | Eigen::ComputeFullV);
  sensor.body_from_sensor.linear() = svd.matrixU() * svd.matrixV().transpose();
  sensor.body_from_sensor.translation() = matrix.topRightCorner<3, 1>();

  const YAML::Node rate = f.require(root, "rate_hz", "20");
  sensor.rate_hz = f.number(rate, "rate_hz");
  if (!(sensor.rate_hz > 0.0)) f.fail(rate, "'rate_hz' must be > 0");

  const YAML::Node resolution = f.require(root, "resolution", "[752, 480]");
  const auto size = f.numbers(resolution, "resolution", 2);
  if (size[0] < 1 || size[1] < 1 || size[0] != std::floor(size[0]) ||
      size[1] != std::floor(size[1]) || size[0] > 65535 || size[1] > 65535)
    f.fail(resolution, "'resolution' must be [width, height] in whole pixels, 1 to 65535");
  sensor.width = static_cast<int>(size[0]);
  sensor.resolution_line = line_of(resolution);
  sensor.height = static_cast<int>(size[1]);

  const YAML::Node camera_model = f.require(root, "camera_model", "pinhole");
  if (f.text(camera_model, "camera_model") != "pinhole")
    f.fail(camera_model,
           fmt::format("unknown camera_model '{}': only pinhole is read", camera_model.Scalar()));
  const YAML::Node intrinsics = f.require(root, "intrinsics", "[fu, fv, cu, cv]");
  const auto k = f.numbers(intrinsics, "intrinsics", 4);
  sensor.lens.fx = k[0];
  sensor.lens.fy = k[1];
  sensor.lens.cx = k[2];
  sensor.lens.cy = k[3];
  if (!(k[0] > 0.0) || !(k[1] > 0.0))
    f.fail(intrinsics, "the focal lengths fu, fv (first two intrinsics) must be > 0");
  if (!(k[2] > 0.0 && k[2] < sensor.width && k[3] > 0.0 && k[3] < sensor.height))
    f.fail(intrinsics, fmt::format("the principal point ({}, {}) lies outside the {}x{} image",
                                   k[2], k[3], sensor.width, sensor.height));

  const YAML::Node model = f.require(root, "distortion_model", "radial-tangential");
  const auto parsed = parse_distortion_model(f.text(model, "distortion_model"));
  if (!parsed)
    f.fail(model, fmt::format("unknown distortion_model '{}': use radial-tangential, "
                              "equidistant or none",
                              model.Scalar()));
  sensor.lens.model = *parsed;
  const YAML::Node coefficients = root["distortion_coefficients"];
  if (sensor.lens.model != DistortionModel::none || coefficients) {
    const YAML::Node c = f.require(root, "distortion_coefficients", "[k1, k2, p1, p2]");
    const auto values = f.numbers(c, "distortion_coefficients", 4);
    for (std::size_t i = 0; i < 4; ++i) sensor.lens.coefficients[i] = values[i];
    if (sensor.lens.model == DistortionModel::none)
      for (double v : values)
        if (v != 0.0)
          f.fail(c,
                 "distortion_model none has no distortion: set the coefficients to 0 or name "
                 "the model");
  }
  return sensor;
}

}  // namespace

// yaml-cpp marks an unclosed flow or an empty value at the end of a file one line past its
// last: the message names a line the file has (core/input_lines).
AslCameraSensor read_asl_camera_sensor(const std::filesystem::path& file) {
  try {
    return read_sensor_file(file);
  } catch (const InputError& e) {
    throw within_lines_of_its_file(e);
  }
}

std::string asl_camera_sensor_yaml(const AslCameraSensor& s, const std::string& comment) {
  std::ostringstream y;
  const auto n = number_text;
  // Quoted: a comment such as "from-bag: /cam0 of x.bag" would otherwise be a YAML map.
  std::string quoted = "'";
  for (const char c : comment)
    if (c != '\n' && c != '\r') quoted += c == '\'' ? std::string("''") : std::string(1, c);
  quoted += "'";
  y << "# General sensor definitions.\nsensor_type: camera\ncomment: " << quoted << "\n\n";
  y << "# Sensor extrinsics wrt. the body-frame.\nT_BS:\n  cols: 4\n  rows: 4\n  data: [";
  const Eigen::Matrix4d m = s.body_from_sensor.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      y << n(m(r, c)) << (r == 3 && c == 3 ? "]\n" : (c == 3 ? ",\n         " : ", "));
  y << "\n# Camera specific definitions.\nrate_hz: " << n(s.rate_hz) << "\n";
  y << "resolution: [" << s.width << ", " << s.height << "]\n";
  y << "camera_model: pinhole\n";
  y << "intrinsics: [" << n(s.lens.fx) << ", " << n(s.lens.fy) << ", " << n(s.lens.cx) << ", "
    << n(s.lens.cy) << "] #fu, fv, cu, cv\n";
  y << "distortion_model: " << to_string(s.lens.model) << "\n";
  const auto& c = s.lens.coefficients;
  y << "distortion_coefficients: [" << n(c[0]) << ", " << n(c[1]) << ", " << n(c[2]) << ", "
    << n(c[3]) << "]\n";
  return y.str();
}

}  // namespace slamtune::dataset
