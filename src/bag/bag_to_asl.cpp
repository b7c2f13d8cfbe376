#include "bag/bag_to_asl.hpp"

#include <fmt/format.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>

#include "bag/kalibr_camchain.hpp"
#include "bag/ros_bag_io.hpp"
#include "core/input_error.hpp"
#include "dataset/asl_sensor.hpp"
#include "dataset/image_file.hpp"

namespace slamtune::bag {
namespace fs = std::filesystem;
namespace {

constexpr const char* kImage = kImageType;
constexpr const char* kCompressed = kCompressedImageType;
constexpr const char* kPose = kPoseStampedType;
constexpr const char* kTransform = kTransformStampedType;
constexpr const char* kOdometry = kOdometryType;

struct Written {
  std::int64_t stamp_ns = 0;
  std::string name;
};

struct TruthPose {
  std::int64_t stamp_ns = 0;
  Eigen::Vector3d position;
  Eigen::Quaterniond orientation;
};

void make_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError(dir.string(), 0, "--out folder cannot be created: choose a writable path");
}

// mono8 / bgr8 / rgb8 -> 8-bit grey rows (luma with the ITU-R BT.601 weights, as libpng's).
std::vector<std::uint8_t> grey_pixels(const BagImage& image, const std::string& where) {
  const std::size_t width = image.width, height = image.height;
  const std::size_t channels = image.encoding == "mono8" ? 1 : 3;
  if (image.encoding != "mono8" && image.encoding != "bgr8" && image.encoding != "rgb8")
    throw InputError(where, 0,
                     fmt::format("image encoding '{}' cannot be read: publish mono8, bgr8 or rgb8 "
                                 "(or sensor_msgs/CompressedImage)",
                                 image.encoding));
  if (width == 0 || height == 0 || image.step < width * channels ||
      image.data.size() < std::size_t{image.step} * height)
    throw InputError(where, 0,
                     fmt::format("a {}x{} {} image with step {} holds {} bytes: the message is "
                                 "truncated",
                                 width, height, image.encoding, image.step, image.data.size()));
  std::vector<std::uint8_t> grey(width * height);
  const int red = image.encoding == "rgb8" ? 0 : 2, blue = 2 - red;
  for (std::size_t y = 0; y < height; ++y) {
    const std::uint8_t* row = image.data.data() + y * image.step;
    std::uint8_t* out = grey.data() + y * width;
    if (channels == 1) {
      std::copy(row, row + width, out);
      continue;
    }
    for (std::size_t x = 0; x < width; ++x) {
      const std::uint8_t* p = row + 3 * x;
      out[x] = static_cast<std::uint8_t>((77 * p[red] + 150 * p[1] + 29 * p[blue] + 128) >> 8);
    }
  }
  return grey;
}

// The file extension of compressed image bytes, told by their first bytes (the format string of
// a CompressedImage is free text).
std::string compressed_extension(const std::vector<std::uint8_t>& data, const std::string& where) {
  static constexpr std::uint8_t kPng[] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (data.size() > 8 && std::equal(std::begin(kPng), std::end(kPng), data.begin())) return ".png";
  if (data.size() > 3 && data[0] == 0xFF && data[1] == 0xD8 && data[2] == 0xFF) return ".jpg";
  throw InputError(where, 0,
                   "a CompressedImage holds neither PNG nor JPEG bytes: only those two are read");
}

void check_topic(const std::map<std::string, std::string>& types, const std::string& topic,
                 const std::vector<std::string>& accepted, const std::string& option,
                 const fs::path& bag) {
  const auto it = types.find(topic);
  if (it == types.end()) {
    std::string present;
    for (const auto& [name, type] : types) present += fmt::format(" {} ({})", name, type);
    throw InputError(bag.string(), 0,
                     fmt::format("{} {}: the bag has no such topic; it has:{}", option, topic,
                                 present.empty() ? " none" : present));
  }
  if (std::find(accepted.begin(), accepted.end(), it->second) == accepted.end())
    throw InputError(bag.string(), 0,
                     fmt::format("{} {}: the topic is of type {}, expected {}", option, topic,
                                 it->second, fmt::join(accepted, " or ")));
}

void sort_and_check(std::vector<Written>& images, const std::string& topic, const fs::path& bag) {
  std::sort(images.begin(), images.end(),
            [](const Written& a, const Written& b) { return a.stamp_ns < b.stamp_ns; });
  for (std::size_t i = 1; i < images.size(); ++i)
    if (images[i].stamp_ns == images[i - 1].stamp_ns)
      throw InputError(bag.string(), 0,
                       fmt::format("topic {} has two images stamped {} ns: each image needs a "
                                   "stamp of its own",
                                   topic, images[i].stamp_ns));
  if (images.empty())
    throw InputError(bag.string(), 0, fmt::format("topic {} holds no image", topic));
}

double rate_of(const std::vector<Written>& images) {
  if (images.size() < 2) return 20.0;
  std::vector<std::int64_t> gaps;
  for (std::size_t i = 1; i < images.size(); ++i)
    gaps.push_back(images[i].stamp_ns - images[i - 1].stamp_ns);
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2),
                   gaps.end());
  return 1e9 / static_cast<double>(gaps[gaps.size() / 2]);
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw InputError(file.string(), 0, "cannot write into the --out folder");
}

}  // namespace

BagToAslSummary bag_to_asl(const BagToAslOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  std::pair<dataset::AslCameraSensor, dataset::AslCameraSensor> cameras;
  if (o.calibration.size() == 1)
    cameras = read_kalibr_camchain(o.calibration[0]);
  else if (o.calibration.size() == 2)
    cameras = {dataset::read_asl_camera_sensor(o.calibration[0]),
               dataset::read_asl_camera_sensor(o.calibration[1])};
  else
    throw InputError("--calibration", 0,
                     "give a Kalibr camchain.yaml, or --calibration twice: the left and the right "
                     "camera's sensor.yaml");
  if (o.left_topic == o.right_topic)
    throw InputError("--right", 0, "the left and right topics must differ");

  std::map<std::string, std::string> types;
  try {
    types = bag_topic_types(o.bag.string());
  } catch (const BagReadError& e) {
    throw InputError(o.bag.string(), 0, std::string("cannot read the ROS 1 bag: ") + e.what());
  }
  check_topic(types, o.left_topic, {kImage, kCompressed}, "--left", o.bag);
  check_topic(types, o.right_topic, {kImage, kCompressed}, "--right", o.bag);
  if (o.ground_truth_topic)
    check_topic(types, *o.ground_truth_topic, {kPose, kTransform, kOdometry}, "--groundtruth",
                o.bag);

  const fs::path mav0 = o.out / "mav0";
  const fs::path dirs[2] = {mav0 / "cam0", mav0 / "cam1"};
  for (const auto& d : dirs) make_folder(d / "data");
  std::vector<std::string> topics{o.left_topic, o.right_topic};
  if (o.ground_truth_topic) topics.push_back(*o.ground_truth_topic);

  BagToAslSummary summary;
  std::vector<Written> written[2];
  std::vector<TruthPose> truth;
  const dataset::AslCameraSensor* sensors[2] = {&cameras.first, &cameras.second};
  const auto on_image = [&](const std::string& topic, BagImage& image) {
    const int camera = topic == o.left_topic ? 0 : 1;
    const std::string where = fmt::format("{}: topic {}", o.bag.string(), topic);
    Written w;
    w.stamp_ns = image.stamp_ns;
    if (!image.compressed) {
      const auto grey = grey_pixels(image, where);
      const auto& sensor = *sensors[camera];
      if (static_cast<int>(image.width) != sensor.width ||
          static_cast<int>(image.height) != sensor.height)
        throw InputError(
            sensor.file.string(), sensor.resolution_line,
            fmt::format("the calibration says {}x{}, but {} carries {}x{} images", sensor.width,
                        sensor.height, topic, image.width, image.height));
      w.name = std::to_string(w.stamp_ns) + ".png";
      dataset::write_gray_png(dirs[camera] / "data" / w.name, grey.data(),
                              static_cast<int>(image.width), static_cast<int>(image.height),
                              image.width);
    } else {
      // PNG or JPEG bytes go to disk as they are: the loader decodes both.
      w.name = std::to_string(w.stamp_ns) + compressed_extension(image.data, where);
      std::ofstream out(dirs[camera] / "data" / w.name, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(image.data.data()),
                static_cast<std::streamsize>(image.data.size()));
      if (!out)
        throw InputError((dirs[camera] / "data" / w.name).string(), 0, "cannot write the image");
    }
    ++(camera == 0 ? summary.left_images : summary.right_images);
    written[camera].push_back(std::move(w));
  };
  const auto on_pose = [&](const std::string& topic, const BagPose& p) {
    TruthPose pose;
    pose.stamp_ns = p.stamp_ns;
    pose.position = {p.position[0], p.position[1], p.position[2]};
    pose.orientation =
        Eigen::Quaterniond(p.orientation[0], p.orientation[1], p.orientation[2], p.orientation[3]);
    if (!(pose.orientation.norm() > 1e-9) || !pose.orientation.coeffs().allFinite() ||
        !pose.position.allFinite())
      throw InputError(o.bag.string(), 0,
                       fmt::format("topic {}: the pose stamped {} ns has a zero or non-finite "
                                   "orientation or position",
                                   topic, pose.stamp_ns));
    pose.orientation.normalize();
    truth.push_back(pose);
  };
  try {
    summary.bytes_read = visit_bag(o.bag.string(), topics, on_image, on_pose);
  } catch (const BagReadError& e) {
    throw InputError(o.bag.string(), 0, std::string("the bag is corrupt: ") + e.what());
  }

  sort_and_check(written[0], o.left_topic, o.bag);
  sort_and_check(written[1], o.right_topic, o.bag);
  for (int camera = 0; camera < 2; ++camera) {
    auto sensor = *sensors[camera];
    sensor.rate_hz = rate_of(written[camera]);
    write_text(dirs[camera] / "sensor.yaml",
               dataset::asl_camera_sensor_yaml(
                   sensor, fmt::format("slamtune dataset from-bag: {} of {}",
                                       camera == 0 ? o.left_topic : o.right_topic,
                                       o.bag.filename().string())));
    std::string csv = "#timestamp [ns],filename\n";
    for (const auto& w : written[camera]) csv += fmt::format("{},{}\n", w.stamp_ns, w.name);
    write_text(dirs[camera] / "data.csv", csv);
  }
  if (o.ground_truth_topic) {
    std::sort(truth.begin(), truth.end(),
              [](const TruthPose& a, const TruthPose& b) { return a.stamp_ns < b.stamp_ns; });
    truth.erase(std::unique(truth.begin(), truth.end(),
                            [](const TruthPose& a, const TruthPose& b) {
                              return a.stamp_ns == b.stamp_ns;
                            }),
                truth.end());
    const fs::path dir = mav0 / "state_groundtruth_estimate0";
    make_folder(dir);
    std::string csv =
        "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],"
        "q_RS_z []\n";
    for (const auto& p : truth)
      csv += fmt::format("{},{},{},{},{},{},{},{}\n", p.stamp_ns, p.position.x(), p.position.y(),
                         p.position.z(), p.orientation.w(), p.orientation.x(), p.orientation.y(),
                         p.orientation.z());
    write_text(dir / "data.csv", csv);
    summary.ground_truth_poses = truth.size();
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace slamtune::bag
