#include "dataset/asl_sequence.hpp"

#include <fmt/format.h>

#include "core/input_error.hpp"
#include "dataset/asl_sensor.hpp"
#include "dataset/asl_stamps.hpp"
#include "dataset/stereo_rectification.hpp"

namespace slamtune::dataset {
namespace fs = std::filesystem;

bool is_asl_folder(const fs::path& folder) {
  if (fs::is_directory(folder / "mav0")) return true;
  return fs::is_directory(folder / "cam0") && fs::is_regular_file(folder / "cam0" / "data.csv");
}

fs::path asl_root(const fs::path& folder) {
  return fs::is_directory(folder / "mav0") ? folder / "mav0" : folder;
}

StereoSequence open_asl_sequence(const fs::path& folder, const FrameRangeSpec& range,
                                 const SequenceOptions& options) {
  const fs::path root = asl_root(folder);
  for (const char* camera : {"cam0", "cam1"})
    if (!fs::is_directory(root / camera))
      throw InputError((root / camera).string(), 0,
                       "the camera folder does not exist: an ASL sequence has mav0/cam0 (left) "
                       "and mav0/cam1 (right)");
  const auto left_sensor = read_asl_camera_sensor(root / "cam0" / "sensor.yaml");
  const auto right_sensor = read_asl_camera_sensor(root / "cam1" / "sensor.yaml");
  auto rectifier =
      std::make_shared<const StereoRectifier>(left_sensor, right_sensor, options.rectify_alpha);

  const auto left_list = read_asl_image_list(root / "cam0" / "data.csv");
  const auto right_list = read_asl_image_list(root / "cam1" / "data.csv");
  const auto pairing = pair_stereo_stamps(left_list, right_list);
  if (pairing.pairs.empty())
    throw InputError((root / "cam1" / "data.csv").string(), 0,
                     "no stamp of cam1 equals one of cam0: the two cameras share no stereo pair");

  StereoSequence seq;
  seq.path = folder;
  seq.layout = SequenceLayout::asl;
  seq.options = options;
  seq.calibration = rectifier->calibration();
  seq.calibration_file = left_sensor.file;
  seq.total_frames = pairing.pairs.size();
  seq.range = resolve_frame_range(range, seq.total_frames, folder.string());
  seq.left_only_stamps = pairing.left_only;
  seq.right_only_stamps = pairing.right_only;
  const auto image = [&](const char* camera, const AslImageEntry& entry) {
    fs::path file = root / camera / "data" / entry.filename;
    if (!fs::is_regular_file(file))
      throw InputError((root / camera / "data.csv").string(), entry.line,
                       fmt::format("the image {} does not exist", file.string()));
    return file;
  };
  for (std::size_t i = seq.range.begin; i < seq.range.end; ++i) {
    const auto& [l, r] = pairing.pairs[i];
    seq.left_images.push_back(image("cam0", left_list[l]));
    seq.right_images.push_back(image("cam1", right_list[r]));
    seq.stamps_ns.push_back(left_list[l].stamp_ns);
    seq.times.push_back(static_cast<double>(left_list[l].stamp_ns) * 1e-9);
  }
  // PNG headers tell the size without decoding (other formats are checked as they load).
  for (const auto* side : {&seq.left_images, &seq.right_images}) {
    const auto& sensor = side == &seq.left_images ? left_sensor : right_sensor;
    const auto& first = side->front();
    if (first.extension() != ".png") continue;
    const auto [width, height] = png_size(first);
    if (width != sensor.width || height != sensor.height)
      throw InputError(
          first.string(), 0,
          fmt::format("the image is {}x{}, but {} line {} says {}x{}", width, height,
                      sensor.file.string(), sensor.resolution_line, sensor.width, sensor.height));
  }
  seq.rectifier = std::move(rectifier);
  seq.body_from_camera = seq.rectifier->body_from_rectified_left();
  for (const char* truth : {"state_groundtruth_estimate0", "mocap0"}) {
    const fs::path file = root / truth / "data.csv";
    if (fs::is_regular_file(file)) {
      seq.ground_truth = file;
      seq.ground_truth_stamped = true;
      break;
    }
  }
  return seq;
}

}  // namespace slamtune::dataset
