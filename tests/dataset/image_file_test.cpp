// The libpng/libjpeg image files: OpenCV's codecs (an independent implementation) check that
// what we write decodes to the same pixels and that what we read matches their decoding.
#include "dataset/image_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "core/input_error.hpp"
#include "dataset/stereo_images.hpp"

namespace fs = std::filesystem;
using namespace slamtune;
using namespace slamtune::dataset;

namespace {

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("slamtune_image_file_" + std::to_string(std::random_device{}()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Smooth shading plus noise, like a rendered camera image.
cv::Mat test_image(int width, int height, unsigned seed) {
  cv::Mat image(height, width, CV_8UC1);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 6.0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      image.at<std::uint8_t>(y, x) =
          cv::saturate_cast<std::uint8_t>(60.0 + 0.4 * x + 0.3 * y + noise(rng));
  return image;
}

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

double max_abs_difference(const cv::Mat& a, const cv::Mat& b) {
  return cv::norm(a, b, cv::NORM_INF);
}

}  // namespace

TEST(ImageFile, WrittenPngDecodesToTheSamePixelsWithOpenCv) {
  TempDir dir;
  const cv::Mat image = test_image(301, 77, 1);  // odd width: rows are not 4-byte aligned
  write_gray_png(dir / "a.png", image.data, image.cols, image.rows, image.step[0]);
  const cv::Mat back = cv::imread((dir / "a.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8UC1);  // 8-bit grey like KITTI's
  ASSERT_EQ(back.cols, 301);
  ASSERT_EQ(back.rows, 77);
  EXPECT_EQ(max_abs_difference(back, image), 0.0);
}

TEST(ImageFile, WriterHonoursTheRowStride) {
  TempDir dir;
  const cv::Mat big = test_image(64, 40, 2);
  const cv::Mat window = big(cv::Rect(5, 3, 50, 30));  // rows 64 bytes apart, 50 wide
  write_gray_png(dir / "w.png", window.data, window.cols, window.rows, window.step[0]);
  const GrayImage back = read_gray_image(dir / "w.png");
  ASSERT_EQ(back.width, 50);
  ASSERT_EQ(back.height, 30);
  EXPECT_EQ(max_abs_difference(
                cv::Mat(30, 50, CV_8UC1, const_cast<std::uint8_t*>(back.pixels.data())), window),
            0.0);
}

TEST(ImageFile, SamePixelsGiveByteIdenticalFiles) {
  TempDir dir;
  const cv::Mat image = test_image(120, 50, 3);
  write_gray_png(dir / "a.png", image.data, image.cols, image.rows, image.step[0]);
  write_gray_png(dir / "b.png", image.data, image.cols, image.rows, image.step[0]);
  EXPECT_EQ(bytes_of(dir / "a.png"), bytes_of(dir / "b.png"));
  cv::Mat other = image.clone();
  other.at<std::uint8_t>(10, 10) ^= 1;
  write_gray_png(dir / "c.png", other.data, other.cols, other.rows, other.step[0]);
  EXPECT_NE(bytes_of(dir / "a.png"), bytes_of(dir / "c.png"));
}

TEST(ImageFile, ReadsPngsOfEveryKindOpenCvWrites) {
  TempDir dir;
  const cv::Mat grey = test_image(97, 31, 4);
  ASSERT_TRUE(cv::imwrite((dir / "grey.png").string(), grey));
  // Default OpenCV compression (LZ77 + adaptive filters), not just our own encoder's output.
  EXPECT_EQ(max_abs_difference(load_gray_image(dir / "grey.png"), grey), 0.0);

  cv::Mat grey16;
  grey.convertTo(grey16, CV_16U, 257.0);  // 8-bit v -> 16-bit v * 257, scales back to v
  ASSERT_TRUE(cv::imwrite((dir / "grey16.png").string(), grey16));
  EXPECT_EQ(max_abs_difference(load_gray_image(dir / "grey16.png"), grey), 0.0);

  // Colour: luma with Rec. 601 weights, as OpenCV's IMREAD_GRAYSCALE, within rounding.
  cv::Mat colour(31, 97, CV_8UC3);
  cv::randu(colour, 0, 256);
  ASSERT_TRUE(cv::imwrite((dir / "colour.png").string(), colour));
  const cv::Mat expected = cv::imread((dir / "colour.png").string(), cv::IMREAD_GRAYSCALE);
  EXPECT_LE(max_abs_difference(load_gray_image(dir / "colour.png"), expected), 1.0);

  cv::Mat rgba(31, 97, CV_8UC4);
  cv::randu(rgba, 0, 256);
  ASSERT_TRUE(cv::imwrite((dir / "rgba.png").string(), rgba));
  const cv::Mat rgba_expected = cv::imread((dir / "rgba.png").string(), cv::IMREAD_GRAYSCALE);
  EXPECT_LE(max_abs_difference(load_gray_image(dir / "rgba.png"), rgba_expected), 1.0);
}

TEST(ImageFile, ReadsJpegsLikeOpenCv) {
  TempDir dir;
  const cv::Mat grey = test_image(160, 90, 5);
  ASSERT_TRUE(cv::imwrite((dir / "grey.jpg").string(), grey, {cv::IMWRITE_JPEG_QUALITY, 95}));
  const cv::Mat opencv_grey = cv::imread((dir / "grey.jpg").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat ours = load_gray_image(dir / "grey.jpg");
  EXPECT_EQ(max_abs_difference(ours, opencv_grey), 0.0);  // same libjpeg, same decoding
  EXPECT_LT(cv::norm(ours, grey, cv::NORM_L1) / static_cast<double>(grey.total()), 3.0);

  cv::Mat colour(90, 160, CV_8UC3);
  cv::randu(colour, 0, 256);
  // The format comes from the bytes, not the name: a JPEG called .png still reads.
  std::vector<std::uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", colour, jpeg));
  std::ofstream((dir / "misnamed.png").string(), std::ios::binary)
      .write(reinterpret_cast<const char*>(jpeg.data()), static_cast<std::streamsize>(jpeg.size()));
  const cv::Mat expected = cv::imread((dir / "misnamed.png").string(), cv::IMREAD_GRAYSCALE);
  const GrayImage image = read_gray_image(dir / "misnamed.png");
  ASSERT_EQ(image.width, 160);
  ASSERT_EQ(image.height, 90);
  // OpenCV converts the decoded RGB; libjpeg takes the stored luma: equal within rounding.
  const cv::Mat ours_colour(90, 160, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  EXPECT_LE(max_abs_difference(ours_colour, expected), 2.0);
}

TEST(ImageFile, BadFilesAreInputErrorsNamingTheFile) {
  TempDir dir;
  std::string message = error_of([&] { read_gray_image(dir / "none.png"); });
  EXPECT_NE(message.find("none.png"), std::string::npos) << message;
  EXPECT_NE(message.find("missing"), std::string::npos) << message;

  std::ofstream(dir / "text.png") << "not an image at all";
  message = error_of([&] { read_gray_image(dir / "text.png"); });
  EXPECT_NE(message.find("text.png"), std::string::npos) << message;
  EXPECT_NE(message.find("neither a PNG nor a JPEG"), std::string::npos) << message;
  EXPECT_FALSE(is_png_or_jpeg(dir / "text.png"));

  const cv::Mat image = test_image(200, 100, 6);
  write_gray_png(dir / "whole.png", image.data, image.cols, image.rows, image.step[0]);
  EXPECT_TRUE(is_png_or_jpeg(dir / "whole.png"));
  const std::string png = bytes_of(dir / "whole.png");
  std::ofstream(dir / "cut.png", std::ios::binary) << png.substr(0, png.size() / 2);
  message = error_of([&] { read_gray_image(dir / "cut.png"); });
  EXPECT_NE(message.find("cut.png"), std::string::npos) << message;
  EXPECT_NE(message.find("PNG decoding failed"), std::string::npos) << message;

  std::string corrupt = png;
  for (std::size_t i = 100; i < 140; ++i) corrupt[i] = static_cast<char>(corrupt[i] ^ 0x5A);
  std::ofstream(dir / "corrupt.png", std::ios::binary) << corrupt;
  message = error_of([&] { read_gray_image(dir / "corrupt.png"); });
  EXPECT_NE(message.find("corrupt.png"), std::string::npos) << message;

  std::vector<std::uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", image, jpeg));
  std::ofstream((dir / "cut.jpg").string(), std::ios::binary)
      .write(reinterpret_cast<const char*>(jpeg.data()),
             static_cast<std::streamsize>(jpeg.size() / 2));
  message = error_of([&] { read_gray_image(dir / "cut.jpg"); });
  EXPECT_NE(message.find("cut.jpg"), std::string::npos) << message;
  EXPECT_NE(message.find("JPEG decoding failed"), std::string::npos) << message;
}

TEST(ImageFile, UnwritablePathIsAnInputErrorNamingTheFile) {
  TempDir dir;
  const cv::Mat image = test_image(10, 10, 7);
  const fs::path file = dir / "no-such-folder" / "x.png";
  const std::string message =
      error_of([&] { write_gray_png(file, image.data, 10, 10, image.step[0]); });
  EXPECT_NE(message.find("x.png"), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(file));
}

TEST(ImageFile, RealKittiFramesDecodeExactlyLikeOpenCv) {
  const fs::path frames = fs::path(SLAMTUNE_SHARED_DIR) / "data" /
                          "kitti-raw-2011_09_26_drive_0001" / "image_00" / "data";
  if (!fs::is_directory(frames)) GTEST_SKIP() << "no " << frames;
  for (const char* name : {"0000000000.png", "0000000107.png"}) {
    const fs::path file = frames / name;
    const cv::Mat expected = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(expected.type(), CV_8UC1) << file;
    const cv::Mat ours = load_gray_image(file);
    ASSERT_EQ(ours.size, expected.size);
    EXPECT_EQ(max_abs_difference(ours, expected), 0.0) << file;
  }
}
