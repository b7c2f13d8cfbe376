#include "bag/kalibr_camchain.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "core/input_error.hpp"

namespace slamtune::bag {
namespace {

std::size_t line_of(const YAML::Node& node) {
  return node.Mark().line >= 0 ? static_cast<std::size_t>(node.Mark().line) + 1 : 1;
}

struct Reader {
  std::filesystem::path file;

  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    throw InputError(file.string(), line_of(node), what);
  }
  YAML::Node require(const YAML::Node& map, const std::string& key) const {
    const YAML::Node node = map[key];
    if (!node)
      fail(map, fmt::format("no key '{}' (Kalibr's camchain.yaml has it per camera)", key));
    return node;
  }
  std::vector<double> numbers(const YAML::Node& node, const std::string& key,
                              std::size_t count) const {
    if (!node.IsSequence() || node.size() != count)
      fail(node, fmt::format("'{}' must be a list of {} numbers", key, count));
    std::vector<double> values;
    for (const auto& item : node) {
      double v = 0.0;
      if (!item.IsScalar() || !YAML::convert<double>::decode(item, v) || !std::isfinite(v))
        fail(item, fmt::format("'{}' must hold numbers only", key));
      values.push_back(v);
    }
    return values;
  }
  Eigen::Isometry3d transform(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 4)
      fail(node, fmt::format("'{}' must be 4 rows of 4", key));
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      const auto row = numbers(node[static_cast<std::size_t>(r)], key, 4);
      for (int c = 0; c < 4; ++c) m(r, c) = row[static_cast<std::size_t>(c)];
    }
    const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>();
    if ((rotation * rotation.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-4 ||
        rotation.determinant() < 0.0)
      fail(node, fmt::format("'{}' is not a rigid transform", key));
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(rotation,
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = svd.matrixU() * svd.matrixV().transpose();
    t.translation() = m.topRightCorner<3, 1>();
    return t;
  }

  dataset::AslCameraSensor camera(const YAML::Node& cam) const {
    dataset::AslCameraSensor s;
    s.file = file;
    const YAML::Node model = require(cam, "camera_model");
    if (!model.IsScalar() || model.Scalar() != "pinhole")
      fail(model, "only camera_model pinhole is read");
    const auto k = numbers(require(cam, "intrinsics"), "intrinsics", 4);
    s.lens.fx = k[0];
    s.lens.fy = k[1];
    s.lens.cx = k[2];
    s.lens.cy = k[3];
    const YAML::Node distortion = require(cam, "distortion_model");
    const auto parsed =
        distortion.IsScalar() ? dataset::parse_distortion_model(distortion.Scalar()) : std::nullopt;
    if (!parsed) fail(distortion, "unknown distortion_model: use radtan, equidistant or none");
    s.lens.model = *parsed;
    const auto d = numbers(require(cam, "distortion_coeffs"), "distortion_coeffs", 4);
    for (std::size_t i = 0; i < 4; ++i) s.lens.coefficients[i] = d[i];
    const YAML::Node resolution = require(cam, "resolution");
    const auto size = numbers(resolution, "resolution", 2);
    if (size[0] < 1 || size[1] < 1 || size[0] > 65535 || size[1] > 65535 ||
        size[0] != std::floor(size[0]) || size[1] != std::floor(size[1]))
      fail(resolution, "'resolution' must be [width, height] in whole pixels");
    s.width = static_cast<int>(size[0]);
    s.height = static_cast<int>(size[1]);
    s.resolution_line = line_of(resolution);
    s.rate_hz = 20.0;  // replaced by the bag's rate
    return s;
  }
};

}  // namespace

std::pair<dataset::AslCameraSensor, dataset::AslCameraSensor> read_kalibr_camchain(
    const std::filesystem::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw InputError(file.string(), 0, "cannot open the calibration file");
  } catch (const YAML::Exception& e) {
    throw InputError(file.string(),
                     e.mark.line >= 0 ? static_cast<std::size_t>(e.mark.line) + 1 : 1,
                     "not valid YAML: " + e.msg);
  }
  const Reader read{file};
  if (!root.IsMap()) throw InputError(file.string(), 1, "a camchain.yaml is a map cam0:, cam1:");
  const YAML::Node cam0 = read.require(root, "cam0");
  const YAML::Node cam1 = read.require(root, "cam1");
  auto left = read.camera(cam0);
  auto right = read.camera(cam1);
  if (const YAML::Node imu = cam0["T_cam_imu"])
    left.body_from_sensor = read.transform(imu, "T_cam_imu").inverse();
  const Eigen::Isometry3d right_from_left =
      read.transform(read.require(cam1, "T_cn_cnm1"), "T_cn_cnm1");
  right.body_from_sensor = left.body_from_sensor * right_from_left.inverse();
  return {left, right};
}

}  // namespace slamtune::bag
