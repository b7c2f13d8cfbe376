// The settings the orbslam2 target writes for stereo_euroc on an ASL sequence: LEFT/RIGHT K, D,
// R and P from the sequence's sensor.yaml and its rectification, checked against
// rectifications computed by hand.
#include "target/orbslam2_euroc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "core/input_error.hpp"
#include "dataset/image_file.hpp"

namespace fs = std::filesystem;
namespace slamtune::target {
namespace {

// Camera x along the body's y, z along the body's z; `angle` turns it about its own y axis.
std::string sensor(double body_y, double angle, const std::string& model = "radial-tangential",
                   const std::string& coefficients = "[0.0, 0.0, 0.0, 0.0]") {
  const double c = std::cos(angle), s = std::sin(angle);
  // R = [0 -1 0; 1 0 0; 0 0 1] * rot_y(angle)
  std::ostringstream y;
  y.precision(17);
  y << "T_BS:\n  cols: 4\n  rows: 4\n  data: [" << 0.0 << ", " << -1.0 << ", " << 0.0 << ", 0.0, "
    << c << ", " << 0.0 << ", " << s << ", " << body_y << ", " << -s << ", " << 0.0 << ", " << c
    << ", 0.0, 0, 0, 0, 1]\n"
    << "rate_hz: 20\nresolution: [64, 48]\ncamera_model: pinhole\n"
    << "intrinsics: [60.0, 60.0, 31.5, 23.5]\ndistortion_model: " << model
    << "\ndistortion_coefficients: " << coefficients << "\n";
  return y.str();
}

class TinyAsl {
 public:
  TinyAsl(double right_angle, const std::string& model = "radial-tangential") {
    root_ =
        fs::temp_directory_path() / ("slamtune_orbeuroc_" + std::to_string(std::random_device{}()));
    const std::vector<std::uint8_t> pixels(64 * 48, 100);
    for (const char* camera : {"cam0", "cam1"}) {
      fs::create_directories(root_ / "mav0" / camera / "data");
      std::ofstream csv(root_ / "mav0" / camera / "data.csv");
      csv << "#timestamp [ns],filename\n";
      for (int i = 0; i < 3; ++i) {
        const auto stamp = std::to_string(1403636579763555584LL + i * 50000000LL);
        csv << stamp << "," << stamp << ".png\n";
        dataset::write_gray_png(root_ / "mav0" / camera / "data" / (stamp + ".png"), pixels.data(),
                                64, 48, 64);
      }
    }
    std::ofstream(root_ / "mav0" / "cam0" / "sensor.yaml") << sensor(0.0, 0.0, model);
    std::ofstream(root_ / "mav0" / "cam1" / "sensor.yaml") << sensor(0.2, right_angle, model);
  }
  ~TinyAsl() { fs::remove_all(root_); }
  const fs::path& root() const { return root_; }

 private:
  fs::path root_;
};

// The numbers of "KEY: !!opencv-matrix ... data: [...]" in a settings text.
std::vector<double> matrix_of(const std::string& text, const std::string& key) {
  const auto at = text.find("\n" + key + ": !!opencv-matrix");
  EXPECT_NE(at, std::string::npos) << key;
  EXPECT_EQ(text.find("\n" + key + ":", at + 1), std::string::npos) << key << " twice";
  const auto open = text.find('[', text.find("data:", at));
  const auto close = text.find(']', open);
  std::istringstream in(text.substr(open + 1, close - open - 1));
  std::vector<double> values;
  std::string token;
  while (std::getline(in, token, ',')) values.push_back(std::stod(token));
  return values;
}

double value_of(const std::string& text, const std::string& key) {
  const auto at = text.find("\n" + key + ": ");
  EXPECT_NE(at, std::string::npos) << key;
  return std::stod(text.substr(at + key.size() + 3));
}

void expect_matrix(const std::vector<double>& got, const std::vector<double>& want,
                   const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < got.size(); ++i)
    EXPECT_NEAR(got[i], want[i], 1e-9) << what << " " << i;
}

const std::string kTemplate =
    "%YAML:1.0\nCamera.fx: 435.2\nCamera.bf: 47.9\nORBextractor.nFeatures: 1500\n"
    "LEFT.K: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [1, 0, 0, 0, 1, 0, 0, 0, "
    "1]\n"
    "ThDepth: 35\n";

}  // namespace

TEST(Orbslam2Euroc, ParallelCamerasGiveTheirOwnIntrinsicsAndIdentityRotations) {
  const TinyAsl asl(0.0);
  const auto sequence = dataset::open_stereo_sequence(asl.root());
  const auto text = orbslam2_euroc_settings(kTemplate, sequence);
  // By hand: identical, parallel, undistorted cameras 0.2 m apart need no rotation, and their
  // rectified projections are K [I | 0] and K [I | -b e_x].
  const std::vector<double> k{60, 0, 31.5, 0, 60, 23.5, 0, 0, 1};
  const std::vector<double> identity{1, 0, 0, 0, 1, 0, 0, 0, 1};
  expect_matrix(matrix_of(text, "LEFT.K"), k, "LEFT.K");
  expect_matrix(matrix_of(text, "RIGHT.K"), k, "RIGHT.K");
  expect_matrix(matrix_of(text, "LEFT.D"), {0, 0, 0, 0, 0}, "LEFT.D");
  expect_matrix(matrix_of(text, "LEFT.R"), identity, "LEFT.R");
  expect_matrix(matrix_of(text, "RIGHT.R"), identity, "RIGHT.R");
  expect_matrix(matrix_of(text, "LEFT.P"), {60, 0, 31.5, 0, 0, 60, 23.5, 0, 0, 0, 1, 0}, "LEFT.P");
  expect_matrix(matrix_of(text, "RIGHT.P"), {60, 0, 31.5, -12, 0, 60, 23.5, 0, 0, 0, 1, 0},
                "RIGHT.P");
  EXPECT_NEAR(value_of(text, "Camera.fx"), 60.0, 1e-9);
  EXPECT_NEAR(value_of(text, "Camera.bf"), 12.0, 1e-9);
  EXPECT_EQ(value_of(text, "LEFT.width"), 64.0);
  EXPECT_EQ(value_of(text, "Camera.fps"), 20.0);
  // The template's own keys stay; its calibration is replaced, not duplicated.
  EXPECT_EQ(value_of(text, "ORBextractor.nFeatures"), 1500.0);
  EXPECT_EQ(value_of(text, "ThDepth"), 35.0);
  EXPECT_EQ(text.find("435.2"), std::string::npos);
}

TEST(Orbslam2Euroc, ATurnedRightCameraIsTurnedBackByItsRectification) {
  // The right camera turned by 1 degree about its y axis, 0.2 m along the left one's x: the
  // baseline already lies along the left camera's x, so by hand R1 = I and R2 = rot_y(-1 deg)
  // (x_rect = R2 x_right undoes the turn), and both projections share one K'.
  const double angle = std::numbers::pi / 180.0;
  const TinyAsl asl(angle);
  const auto sequence = dataset::open_stereo_sequence(asl.root());
  const auto text = orbslam2_euroc_settings(kTemplate, sequence);
  const double c = std::cos(angle), s = std::sin(angle);
  expect_matrix(matrix_of(text, "LEFT.R"), {1, 0, 0, 0, 1, 0, 0, 0, 1}, "LEFT.R");
  // x_right = R^T x_left with R = rot_y(angle) the right camera's orientation in the left frame:
  // rectifying it applies R.
  expect_matrix(matrix_of(text, "RIGHT.R"), {c, 0, s, 0, 1, 0, -s, 0, c}, "RIGHT.R");
  const auto p1 = matrix_of(text, "LEFT.P"), p2 = matrix_of(text, "RIGHT.P");
  ASSERT_EQ(p1.size(), 12u);
  EXPECT_NEAR(p2[0], p1[0], 1e-12);
  EXPECT_NEAR(p2[2], p1[2], 1e-12);  // zero disparity at infinity
  EXPECT_NEAR(p2[6], p1[6], 1e-12);  // same rows
  EXPECT_NEAR(p2[3], -0.2 * p1[0], 1e-9);
  EXPECT_NEAR(value_of(text, "Camera.bf"), 0.2 * p1[0], 1e-9);
}

TEST(Orbslam2Euroc, RefusesEquidistantLenses) {
  const TinyAsl asl(0.0, "equidistant");
  const auto sequence = dataset::open_stereo_sequence(asl.root());
  try {
    orbslam2_euroc_settings(kTemplate, sequence);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("radial-tangential model only"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cam0/sensor.yaml"), std::string::npos);
  }
}

TEST(Orbslam2Euroc, TheViewListsTheRangesStampsAndLinksItsImages) {
  const TinyAsl asl(0.0);
  const auto sequence = dataset::open_stereo_sequence(asl.root(), dataset::FrameRangeSpec{1, 3});
  const auto work = asl.root() / "work";
  const auto view = make_euroc_view(sequence, work);
  std::ifstream times(view.times);
  std::string first, second, third;
  times >> first >> second;
  EXPECT_EQ(first, "1403636579813555584");
  EXPECT_EQ(second, "1403636579863555584");
  EXPECT_FALSE(times >> third);
  EXPECT_TRUE(fs::is_symlink(view.left / "1403636579813555584.png"));
  EXPECT_TRUE(fs::exists(view.right / "1403636579863555584.png"));
}

}  // namespace slamtune::target
