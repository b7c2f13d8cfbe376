#include "dataset/stereo_images.hpp"

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "dataset/image_file.hpp"
#include "dataset/stereo_rectification.hpp"

namespace slamtune::dataset {

cv::Mat load_gray_image(const std::filesystem::path& file) {
  cv::Mat image;
  // Decodes straight into the cv::Mat (libpng/libjpeg, see image_file.hpp): no copy.
  read_gray_image(file, [&image](int width, int height) {
    image.create(height, width, CV_8UC1);
    return PixelDestination{image.data, image.step[0]};
  });
  return image;
}

StereoImages load_stereo_images(const StereoSequence& sequence, std::size_t i) {
  if (i >= sequence.frame_count())
    throw InputError(
        sequence.path.string(), 0,
        fmt::format("frame {} is outside the {} frames in use", i, sequence.frame_count()));
  StereoImages images{load_gray_image(sequence.left_images[i]),
                      load_gray_image(sequence.right_images[i])};
  // Raw ASL images are checked against their sensor's resolution (equal to the rectified one).
  const auto& calib = sequence.calibration;
  for (const auto* which : {&sequence.left_images[i], &sequence.right_images[i]}) {
    const cv::Mat& image = which == &sequence.left_images[i] ? images.left : images.right;
    if (calib.width > 0 && (image.cols != calib.width || image.rows != calib.height))
      throw InputError(which->string(), 0,
                       fmt::format("image is {}x{}, the sequence's first image is {}x{}",
                                   image.cols, image.rows, calib.width, calib.height));
  }
  if (sequence.rectifier) {
    StereoImages rectified;
    sequence.rectifier->rectify(images.left, images.right, rectified.left, rectified.right);
    return rectified;
  }
  return images;
}

}  // namespace slamtune::dataset
