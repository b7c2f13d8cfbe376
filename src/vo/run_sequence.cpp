#include "vo/run_sequence.hpp"

#include <opencv2/core/utility.hpp>

#include "dataset/stereo_images.hpp"
#include "vo/stereo_slam.hpp"

namespace slamtune::vo {

StereoCamera camera_from(const dataset::StereoCalibration& c) {
  return {c.fx, c.fy, c.cx, c.cy, c.baseline, c.width, c.height};
}

SequenceRun run_sequence(const dataset::StereoSequence& sequence, const Settings& settings,
                         std::uint64_t seed, int threads,
                         const std::function<void(std::size_t)>& progress) {
  cv::setNumThreads(threads <= 1 ? 0 : threads);  // 0: OpenCV runs everything sequentially
  StereoSlam slam(settings, camera_from(sequence.calibration), seed, threads);
  SequenceRun run;
  run.trajectory.reserve(sequence.frame_count(), true);
  for (std::size_t i = 0; i < sequence.frame_count(); ++i) {
    const double start = thread_cpu_seconds();
    const auto images = dataset::load_stereo_images(sequence, i);
    slam.stats().time(Stage::load) += thread_cpu_seconds() - start;
    const auto result = slam.process(images.left, images.right, sequence.times[i]);
    run.trajectory.push_back(sequence.times[i], result.Twc.translation(),
                             Eigen::Quaterniond(result.Twc.rotation()).normalized());
    if (progress) progress(i);
    if (result.lost_beyond_recovery) {
      run.lost_beyond_recovery = true;
      break;
    }
  }
  run.stats = slam.stats();
  return run;
}

}  // namespace slamtune::vo
