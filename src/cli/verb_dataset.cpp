// slamtune dataset from-bag: a ROS 1 bag's stereo images and ground truth as an ASL folder (see
// docs/usage/sequences.md).
#include <fmt/format.h>

#include <iostream>

#include "cli/verb_registry.hpp"
#include "core/input_error.hpp"
#ifdef SLAMTUNE_HAVE_ROSBAG
#include "bag/bag_to_asl.hpp"
#endif

namespace {

struct FromBagArgs {
  std::string bag, left, right, ground_truth, out;
  std::vector<std::string> calibration;
};

const slamtune::cli::VerbRegistrar reg{
    21, "dataset", [](CLI::App& app, int& exit_code) {
      auto args = std::make_shared<FromBagArgs>();
      auto* dataset = app.add_subcommand("dataset", "Sequences from other formats");
      dataset->require_subcommand(1);
      auto* from_bag = dataset->add_subcommand(
          "from-bag",
          "Write a ROS 1 bag's stereo images (sensor_msgs/Image mono8/bgr8/rgb8 or "
          "CompressedImage) and ground truth (PoseStamped, TransformStamped, Odometry) as an ASL "
          "folder (mav0/cam0, mav0/cam1, state_groundtruth_estimate0)");
      from_bag->add_option("bag", args->bag, "the ROS 1 bag")->required();
      from_bag->add_option("--left", args->left, "topic of the left camera's images")->required();
      from_bag->add_option("--right", args->right, "topic of the right camera's images")
          ->required();
      from_bag->add_option("--groundtruth", args->ground_truth,
                           "topic of the ground-truth poses (the body frame's)");
      from_bag
          ->add_option("--calibration", args->calibration,
                       "a Kalibr camchain.yaml, or twice: the left and right cameras' sensor.yaml")
          ->required();
      from_bag->add_option("--out", args->out, "output folder (created if missing)")->required();
      from_bag->callback([args, &exit_code] {
#ifdef SLAMTUNE_HAVE_ROSBAG
        slamtune::bag::BagToAslOptions options;
        options.bag = args->bag;
        options.left_topic = args->left;
        options.right_topic = args->right;
        if (!args->ground_truth.empty()) options.ground_truth_topic = args->ground_truth;
        for (const auto& c : args->calibration) options.calibration.emplace_back(c);
        options.out = args->out;
        const auto s = slamtune::bag::bag_to_asl(options);
        std::cout << fmt::format(
            "wrote {} left and {} right images and {} ground-truth poses to {} in {:.2f} s "
            "({:.0f} images/s, {:.1f} MB/s of messages)\n",
            s.left_images, s.right_images, s.ground_truth_poses, args->out, s.seconds,
            static_cast<double>(s.left_images + s.right_images) / s.seconds,
            static_cast<double>(s.bytes_read) / 1e6 / s.seconds);
        exit_code = slamtune::kExitOk;
#else
        throw slamtune::InputError(
            "dataset from-bag", 0,
            "this slamtune was built without ROS bag support: install librosbag-storage-dev "
            "libsensor-msgs-dev libgeometry-msgs-dev libnav-msgs-dev (scripts/install-deps.sh) "
            "and rebuild");
#endif
      });
    }};

}  // namespace
