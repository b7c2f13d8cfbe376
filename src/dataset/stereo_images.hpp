#pragma once
// Decoding the images of a stereo sequence: 8-bit grayscale, left and right of equal size.

#include <opencv2/core/mat.hpp>

#include "dataset/stereo_sequence.hpp"

namespace slamtune::dataset {

struct StereoImages {
  cv::Mat left;   // CV_8UC1
  cv::Mat right;  // CV_8UC1, same size as left
};

// Loads used frame i (0-based within the sequence's range). Colour images are converted to
// grayscale. Throws InputError naming the file when it is missing, unreadable or of the wrong size.
StereoImages load_stereo_images(const StereoSequence& sequence, std::size_t i);

// One grayscale image; throws InputError naming the file.
cv::Mat load_gray_image(const std::filesystem::path& file);

}  // namespace slamtune::dataset
