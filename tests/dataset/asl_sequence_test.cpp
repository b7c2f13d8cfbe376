// The ASL loader on hand-written folders: descriptors, stereo pairing by stamp, nanosecond
// stamps, ground truth, frame ranges, and every bad input the loader must refuse with file:line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "core/input_error.hpp"
#include "dataset/asl_sensor.hpp"
#include "dataset/asl_sequence.hpp"
#include "dataset/asl_stamps.hpp"
#include "dataset/stereo_images.hpp"
#include "dataset/stereo_rectification.hpp"

namespace fs = std::filesystem;
using namespace slamtune;
using namespace slamtune::dataset;

namespace {

constexpr std::int64_t kFirst = 1403636579763555584;  // not representable as double seconds
constexpr std::int64_t kStep = 50'000'000;

// A camera looking along the body's z with its x along the body's y, at body y = `body_y`.
std::string sensor_yaml(double body_y, const std::string& model = "radial-tangential",
                        const std::string& resolution = "[64, 48]",
                        const std::string& intrinsics = "[60.0, 60.0, 31.5, 23.5]") {
  std::ostringstream y;
  y << "sensor_type: camera\n"
    << "T_BS:\n  cols: 4\n  rows: 4\n"
    << "  data: [0.0, -1.0, 0.0, 0.0,\n         1.0, 0.0, 0.0, " << body_y << ",\n"
    << "         0.0, 0.0, 1.0, 0.01,\n         0.0, 0.0, 0.0, 1.0]\n"
    << "rate_hz: 20\n"
    << "resolution: " << resolution << "\n"
    << "camera_model: pinhole\n"
    << "intrinsics: " << intrinsics << "\n"
    << "distortion_model: " << model << "\n"
    << "distortion_coefficients: [-0.05, 0.01, 0.0, 0.0]\n";
  return y.str();
}

// A mav0 folder of 64x48 images with the given stamps per camera.
class AslFolder {
 public:
  AslFolder(const std::vector<std::int64_t>& left, const std::vector<std::int64_t>& right) {
    root_ = fs::temp_directory_path() / ("slamtune_asl_" + std::to_string(std::random_device{}()) +
                                         "_" + std::to_string(counter_++));
    const cv::Mat image(48, 64, CV_8UC1, cv::Scalar(90));
    for (int camera = 0; camera < 2; ++camera) {
      const fs::path dir = root_ / "mav0" / (camera == 0 ? "cam0" : "cam1");
      fs::create_directories(dir / "data");
      std::ofstream csv(dir / "data.csv");
      csv << "#timestamp [ns],filename\n";
      for (const auto stamp : camera == 0 ? left : right) {
        csv << stamp << "," << stamp << ".png\n";
        cv::imwrite((dir / "data" / (std::to_string(stamp) + ".png")).string(), image);
      }
    }
    // cam1 is 0.1 m to the right of cam0 (along the cameras' x, the body's y).
    write("mav0/cam0/sensor.yaml", sensor_yaml(0.05));
    write("mav0/cam1/sensor.yaml", sensor_yaml(0.15));
  }
  ~AslFolder() { fs::remove_all(root_); }
  void write(const std::string& relative, const std::string& text) const {
    fs::create_directories((root_ / relative).parent_path());
    std::ofstream(root_ / relative) << text;
  }
  fs::path file(const std::string& relative) const { return root_ / relative; }
  const fs::path& root() const { return root_; }

 private:
  static inline int counter_ = 0;
  fs::path root_;
};

std::vector<std::int64_t> stamps(int n) {
  std::vector<std::int64_t> s;
  for (int i = 0; i < n; ++i) s.push_back(kFirst + i * kStep);
  return s;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AslSequence, OpensPairsRectifiesAndKeepsNanosecondStamps) {
  const AslFolder folder(stamps(5), stamps(5));
  const auto seq = open_stereo_sequence(folder.root());
  EXPECT_EQ(seq.layout, SequenceLayout::asl);
  EXPECT_EQ(seq.frame_count(), 5u);
  ASSERT_EQ(seq.stamps_ns.size(), 5u);
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(seq.stamps_ns[static_cast<std::size_t>(i)], kFirst + i * kStep);
  // The double seconds are what pairing with an estimate uses; the integer is the exact stamp.
  EXPECT_NEAR(seq.times[1] - seq.times[0], 0.05, 1e-6);
  ASSERT_TRUE(seq.rectifier);
  EXPECT_NEAR(seq.calibration.baseline, 0.1, 1e-9);
  EXPECT_EQ(seq.calibration.width, 64);
  EXPECT_FALSE(seq.ground_truth.has_value());
  // The rectified left camera in the body frame: T_BS of cam0 (the cameras are parallel, so the
  // rectifying rotation is the identity).
  ASSERT_TRUE(seq.body_from_camera);
  EXPECT_NEAR(seq.body_from_camera->translation().y(), 0.05, 1e-9);
  const auto images = load_stereo_images(seq, 2);
  EXPECT_EQ(images.left.cols, 64);
  EXPECT_EQ(images.left.rows, 48);
  // The mav0 folder itself is accepted too, and a frame range cuts the pairs.
  const auto part = open_stereo_sequence(folder.root() / "mav0", parse_frame_range("1:3"));
  ASSERT_EQ(part.frame_count(), 2u);
  EXPECT_EQ(part.stamps_ns[0], kFirst + kStep);
}

TEST(AslSequence, UnmatchedStereoStampsAreReportedNotPaired) {
  auto left = stamps(6), right = stamps(6);
  left.erase(left.begin() + 2);  // cam0 missed frame 2
  right[4] += 1000;              // cam1's frame 4 is 1 us late: no partner
  const AslFolder folder(left, right);
  const auto seq = open_stereo_sequence(folder.root());
  EXPECT_EQ(seq.frame_count(), 4u);  // 0, 1, 3, 5
  EXPECT_EQ(seq.stamps_ns[2], kFirst + 3 * kStep);
  EXPECT_EQ(seq.left_only_stamps, (std::vector<std::int64_t>{kFirst + 4 * kStep}));
  EXPECT_EQ(seq.right_only_stamps,
            (std::vector<std::int64_t>{kFirst + 2 * kStep, kFirst + 4 * kStep + 1000}));
}

TEST(AslSequence, FindsEurocAndTumViGroundTruth) {
  const AslFolder folder(stamps(3), stamps(3));
  folder.write("mav0/mocap0/data.csv", "#timestamp [ns],p_RS_R_x [m]\n");
  auto seq = open_stereo_sequence(folder.root());
  ASSERT_TRUE(seq.ground_truth);
  EXPECT_EQ(seq.ground_truth->parent_path().filename(), "mocap0");
  EXPECT_TRUE(seq.ground_truth_stamped);
  folder.write("mav0/state_groundtruth_estimate0/data.csv", "#timestamp\n");
  seq = open_stereo_sequence(folder.root());
  EXPECT_EQ(seq.ground_truth->parent_path().filename(), "state_groundtruth_estimate0");
}

TEST(AslSequence, RefusesMissingOrMalformedSensorKeys) {
  const AslFolder folder(stamps(3), stamps(3));
  const auto sensor = folder.file("mav0/cam0/sensor.yaml").string();
  // Missing key: named, at the file's first line, with an example.
  auto text = sensor_yaml(0.05);
  folder.write("mav0/cam0/sensor.yaml", text.substr(0, text.find("intrinsics")) +
                                            text.substr(text.find("distortion_model")));
  auto error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find(sensor + ":1:"), std::string::npos) << error;
  EXPECT_NE(error.find("no key 'intrinsics'"), std::string::npos) << error;
  // Malformed: three intrinsics, on line 12.
  folder.write("mav0/cam0/sensor.yaml",
               sensor_yaml(0.05, "radial-tangential", "[64, 48]", "[60.0, 60.0, 31.5]"));
  error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find(sensor + ":12:"), std::string::npos) << error;
  EXPECT_NE(error.find("'intrinsics' must be a list of 4 numbers"), std::string::npos) << error;
  // Text where a number belongs.
  folder.write("mav0/cam0/sensor.yaml",
               sensor_yaml(0.05, "radial-tangential", "[64, 48]", "[60.0, sixty, 31.5, 23.5]"));
  error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find(sensor + ":12:"), std::string::npos) << error;
  // Unknown distortion model, on its line.
  folder.write("mav0/cam0/sensor.yaml", sensor_yaml(0.05, "double-sphere"));
  error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find(sensor + ":13:"), std::string::npos) << error;
  EXPECT_NE(error.find("unknown distortion_model 'double-sphere'"), std::string::npos) << error;
  // Not YAML at all.
  folder.write("mav0/cam0/sensor.yaml", "T_BS: [1, 2\nrate_hz: 20\n");
  error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find(sensor + ":"), std::string::npos) << error;
  // A T_BS that is no rigid transform.
  folder.write("mav0/cam0/sensor.yaml", [] {
    auto t = sensor_yaml(0.05);
    t.replace(t.find("[0.0, -1.0"), 10, "[2.0, -1.0");
    return t;
  }());
  error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find("not a rigid transform"), std::string::npos) << error;
}

TEST(AslSequence, RefusesDifferentResolutions) {
  const AslFolder folder(stamps(3), stamps(3));
  folder.write("mav0/cam0/sensor.yaml", sensor_yaml(0.05, "radial-tangential", "[64, 40]"));
  // cam0 says 64x40, cam1 64x48: the right camera's resolution line is named.
  const auto error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find(folder.file("mav0/cam1/sensor.yaml").string() + ":10:"), std::string::npos)
      << error;
  EXPECT_NE(error.find("equal resolutions"), std::string::npos) << error;
}

TEST(AslSequence, RefusesImagesOfAnotherSizeThanTheSensorSays) {
  const AslFolder folder(stamps(3), stamps(3));
  folder.write("mav0/cam0/sensor.yaml", sensor_yaml(0.05, "radial-tangential", "[80, 48]"));
  folder.write("mav0/cam1/sensor.yaml", sensor_yaml(0.15, "radial-tangential", "[80, 48]"));
  const auto error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find("the image is 64x48"), std::string::npos) << error;
}

TEST(AslSequence, RefusesUnsortedAndDuplicatedStamps) {
  const AslFolder folder(stamps(3), stamps(3));
  const auto csv = folder.file("mav0/cam1/data.csv").string();
  const auto line = [](std::int64_t s) {
    return std::to_string(s) + "," + std::to_string(s) + ".png\n";
  };
  folder.write("mav0/cam1/data.csv", "#timestamp [ns],filename\n" + line(kFirst) +
                                         line(kFirst + 2 * kStep) + line(kFirst + kStep));
  auto error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find(csv + ":4:"), std::string::npos) << error;
  EXPECT_NE(error.find("is before the stamp of line 3"), std::string::npos) << error;
  folder.write("mav0/cam1/data.csv", "#timestamp [ns],filename\n" + line(kFirst) +
                                         line(kFirst + kStep) + line(kFirst + kStep));
  error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find(csv + ":4:"), std::string::npos) << error;
  EXPECT_NE(error.find("repeats the stamp of line 3"), std::string::npos) << error;
  folder.write("mav0/cam1/data.csv", "#timestamp [ns],filename\n1.5e18,x.png\n");
  error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find(csv + ":2:"), std::string::npos) << error;
  EXPECT_NE(error.find("whole nanoseconds"), std::string::npos) << error;
  folder.write("mav0/cam1/data.csv", "#timestamp [ns],filename\n" + line(kFirst + 7));
  error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find("share no stereo pair"), std::string::npos) << error;
}

TEST(AslSequence, RefusesAMissingImageAndALensModelMix) {
  const AslFolder folder(stamps(3), stamps(3));
  fs::remove(folder.file("mav0/cam0/data/" + std::to_string(kFirst + kStep) + ".png"));
  auto error = error_of([&] { open_stereo_sequence(folder.root()); });
  EXPECT_NE(error.find(folder.file("mav0/cam0/data.csv").string() + ":3:"), std::string::npos)
      << error;
  const AslFolder mixed(stamps(3), stamps(3));
  mixed.write("mav0/cam1/sensor.yaml", sensor_yaml(0.15, "equidistant"));
  error = error_of([&] { open_stereo_sequence(mixed.root()); });
  EXPECT_NE(error.find("both must be equidistant or neither"), std::string::npos) << error;
}

TEST(AslSequence, RefusesARectifyAlphaOutsideZeroToOne) {
  const AslFolder folder(stamps(3), stamps(3));
  SequenceOptions options;
  options.rectify_alpha = 1.5;
  const auto error = error_of([&] { open_stereo_sequence(folder.root(), {}, options); });
  EXPECT_NE(error.find("--rectify-alpha"), std::string::npos) << error;
}

TEST(AslSequence, AlphaOneKeepsMorePixelsThanAlphaZero) {
  const AslFolder folder(stamps(2), stamps(2));
  SequenceOptions keep_all;
  keep_all.rectify_alpha = 1.0;
  const auto cropped = open_stereo_sequence(folder.root());
  const auto whole = open_stereo_sequence(folder.root(), {}, keep_all);
  // Barrel distortion: keeping every pixel needs a shorter rectified focal length.
  EXPECT_LT(whole.calibration.fx, cropped.calibration.fx);
}

TEST(AslSensor, AWrittenSensorYamlReadsBackWhateverItsComment) {
  const AslFolder folder(stamps(2), stamps(2));
  auto sensor = read_asl_camera_sensor(folder.file("mav0/cam0/sensor.yaml"));
  // A comment with ": " and quotes once made the written file a YAML map error.
  folder.write("mav0/cam0/sensor.yaml",
               asl_camera_sensor_yaml(sensor, "from-bag: /cam0/image_raw of 'drive.bag'"));
  const auto again = read_asl_camera_sensor(folder.file("mav0/cam0/sensor.yaml"));
  EXPECT_EQ(again.width, sensor.width);
  EXPECT_EQ(again.lens.coefficients, sensor.lens.coefficients);
  EXPECT_TRUE(again.body_from_sensor.isApprox(sensor.body_from_sensor, 1e-12));
}
