// Bad arguments and folders give InputErrors that name the option or file; --textures works.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/input_error.hpp"
#include "synth/photo_textures.hpp"
#include "synth/sequence_generator.hpp"
#include "temp_folder.hpp"

namespace slamtune::synth {
namespace {

using testing::TempFolder;

std::string error_of(const SynthOptions& options, const std::filesystem::path& out) {
  try {
    generate_sequence(options, out);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

SynthOptions tiny() {
  SynthOptions o;
  o.preset = "small";
  o.frames = 2;
  return o;
}

TEST(Options, BadValuesNameTheOption) {
  TempFolder dir("bad");
  SynthOptions o = tiny();
  o.frames = 0;
  EXPECT_NE(error_of(o, dir.path()).find("--frames"), std::string::npos);
  o = tiny();
  o.preset = "huge";
  EXPECT_NE(error_of(o, dir.path()).find("--preset"), std::string::npos);
  o = tiny();
  o.noise_sigma = -1.0;
  EXPECT_NE(error_of(o, dir.path()).find("--noise"), std::string::npos);
  o = tiny();
  o.exposure_drift = 2.0;
  EXPECT_NE(error_of(o, dir.path()).find("--exposure-drift"), std::string::npos);
  o = tiny();
  o.threads = 0;
  EXPECT_NE(error_of(o, dir.path()).find("--threads"), std::string::npos);
  o = tiny();
  o.trajectory = TrajectoryKind::loop;
  o.frames = 10;
  EXPECT_NE(error_of(o, dir.path()).find("loop"), std::string::npos);
  EXPECT_THROW(trajectory_kind_from_string("zigzag"), InputError);
  EXPECT_EQ(trajectory_kind_from_string("loop"), TrajectoryKind::loop);
}

TEST(Options, UnwritableOutputFolderIsAnInputError) {
  TempFolder dir("unwritable");
  const auto file = dir.path() / "a-file";
  std::ofstream(file) << "x";
  // A path below a regular file can never be created.
  const std::string message = error_of(tiny(), file / "sequence");
  EXPECT_NE(message.find("--out"), std::string::npos) << message;
  EXPECT_NE(message.find("a-file"), std::string::npos) << message;
}

TEST(Options, TexturesFolderWithoutImagesIsAnInputError) {
  TempFolder dir("notex");
  std::ofstream(dir.path() / "readme.txt") << "no images here";
  SynthOptions o = tiny();
  o.textures_dir = dir.path();
  const std::string message = error_of(o, dir.path() / "out");
  EXPECT_NE(message.find("no .png/.jpg"), std::string::npos) << message;
  o.textures_dir = dir.path() / "missing";
  EXPECT_NE(error_of(o, dir.path() / "out").find("--textures"), std::string::npos);
  // A file that claims to be an image but is not one names the file.
  std::ofstream(dir.path() / "broken.png") << "not a png";
  o.textures_dir = dir.path();
  EXPECT_NE(error_of(o, dir.path() / "out").find("broken.png"), std::string::npos);
}

TEST(Options, TexturesFromPhotographsAreMappedOntoTheStreet) {
  TempFolder photos("photos");
  // Two "photographs": random blocks, and stripes; not powers of two in size.
  cv::Mat blocks(300, 500, CV_8UC1), stripes(200, 333, CV_8UC1);
  cv::RNG rng(5);
  for (int y = 0; y < blocks.rows; ++y)
    for (int x = 0; x < blocks.cols; ++x)
      blocks.at<std::uint8_t>(y, x) =
          static_cast<std::uint8_t>(((x / 10 * 7 + y / 10 * 13) % 9) * 25);
  rng.fill(stripes, cv::RNG::UNIFORM, 0, 255);
  ASSERT_TRUE(cv::imwrite((photos.path() / "a.png").string(), blocks));
  ASSERT_TRUE(cv::imwrite((photos.path() / "b.jpg").string(), stripes));
  const auto textures = load_photo_textures(photos.path());
  ASSERT_EQ(textures.size(), 2u);
  EXPECT_EQ(textures[0].width(), 256);
  EXPECT_EQ(textures[0].height(), 256);
  EXPECT_EQ(textures[1].width(), 256);
  EXPECT_EQ(textures[1].height(), 128);

  TempFolder out_photo("out-photo");
  TempFolder out_procedural("out-proc");
  SynthOptions o = tiny();
  generate_sequence(o, out_procedural.path());
  o.textures_dir = photos.path();
  generate_sequence(o, out_photo.path());
  const cv::Mat a =
      cv::imread((out_photo.path() / "image_0/000001.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat b =
      cv::imread((out_procedural.path() / "image_0/000001.png").string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size, b.size);
  // Same geometry, other surfaces: the images differ clearly.
  EXPECT_GT(cv::norm(a, b, cv::NORM_L1) / static_cast<double>(a.total()), 10.0);
}

}  // namespace
}  // namespace slamtune::synth
