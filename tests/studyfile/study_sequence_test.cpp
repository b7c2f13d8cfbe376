// A study's ASL keys (rectify_alpha, ground_truth: {offset, max_diff}): read from the study
// file, refused with line and column when out of range, refused on a sequence that is not ASL,
// and carried into the SequenceRef a run is scored with.
#include "studyfile/study_sequence.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "core/input_error.hpp"
#include "target/pose_frames.hpp"
#include "tiny_sequences.hpp"
#include "traj/trajectory_io.hpp"

namespace slamtune::studyfile {
namespace {

using slamtune::testing::TinyAsl;
using slamtune::testing::write_tiny_kitti;

std::string study_text(const std::string& sequence_entry) {
  return "study: demo\n"
         "target: {kind: stvo}\n"
         "sequences:\n"
         "  mh01: " +
         sequence_entry +
         "\n"
         "steps:\n"
         "  - baseline: {sequences: [mh01], repeats: 2}\n";
}

StudyFile parse(const std::string& entry) {
  return parse_study_file(study_text(entry), "/tmp/study.yaml");
}

std::string error_of(const std::string& entry) {
  try {
    parse(entry);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(StudySequence, TheStudyFileReadsRectifyAlphaAndTheGroundTruthAssociation) {
  const auto study = parse(
      "{path: data/MH_01/mav0, frames: 0:400, rectify_alpha: 0.5,\n"
      "         ground_truth: {offset: -0.005, max_diff: 0.02}}");
  const auto& entry = study.sequences.at(0);
  EXPECT_EQ(entry.frames, "0:400");
  EXPECT_DOUBLE_EQ(entry.rectify_alpha, 0.5);
  EXPECT_DOUBLE_EQ(entry.ground_truth_offset, -0.005);
  EXPECT_DOUBLE_EQ(entry.ground_truth_max_diff, 0.02);
  EXPECT_EQ(entry.rectify_alpha_line, 4u);
  EXPECT_EQ(entry.ground_truth_line, 5u);
  EXPECT_DOUBLE_EQ(sequence_options(entry).rectify_alpha, 0.5);

  // Without the keys: alpha 0, evo's association (offset 0, 0.01 s), no line to refuse.
  const auto plain = parse("{path: data/MH_01/mav0}").sequences.at(0);
  EXPECT_DOUBLE_EQ(plain.rectify_alpha, 0.0);
  EXPECT_DOUBLE_EQ(plain.ground_truth_offset, 0.0);
  EXPECT_DOUBLE_EQ(plain.ground_truth_max_diff, 0.01);
  EXPECT_EQ(plain.rectify_alpha_line, 0u);
  EXPECT_EQ(plain.ground_truth_line, 0u);
  // Only one of the two association keys: the other keeps its default.
  const auto offset_only =
      parse("{path: data/MH_01/mav0, ground_truth: {offset: 0.25}}").sequences.at(0);
  EXPECT_DOUBLE_EQ(offset_only.ground_truth_offset, 0.25);
  EXPECT_DOUBLE_EQ(offset_only.ground_truth_max_diff, 0.01);
}

TEST(StudySequence, BadValuesAreRefusedWithLineColumnAndWhatTheyMustBe) {
  auto error = error_of("{path: a/mav0, rectify_alpha: 1.5}");
  EXPECT_NE(error.find("/tmp/study.yaml:4:39: sequences.mh01.rectify_alpha: must be a number from "
                       "0 to 1 (got 1.5)"),
            std::string::npos)
      << error;
  error = error_of("{path: a/mav0, rectify_alpha: -0.1}");
  EXPECT_NE(error.find("/tmp/study.yaml:4:39:"), std::string::npos) << error;
  error = error_of("{path: a/mav0, ground_truth: {max_diff: 0}}");
  EXPECT_NE(error.find("/tmp/study.yaml:4:49: sequences.mh01.ground_truth.max_diff: must be a "
                       "number > 0 (got 0)"),
            std::string::npos)
      << error;
  error = error_of("{path: a/mav0, ground_truth: {offset: x}}");
  EXPECT_NE(
      error.find("/tmp/study.yaml:4:47: sequences.mh01.ground_truth.offset: must be a number"),
      std::string::npos)
      << error;
  error = error_of("{path: a/mav0, ground_truth: {offset: .inf}}");
  EXPECT_NE(error.find("/tmp/study.yaml:4:47:"), std::string::npos) << error;
  error = error_of("{path: a/mav0, ground_truth: {max_dif: 0.02}}");
  EXPECT_NE(error.find("max_diff"), std::string::npos) << error;  // did you mean
}

TEST(StudySequence, ADifferentAlphaGivesADifferentRectification) {
  const TinyAsl asl(4);
  auto entry = parse("{path: " + asl.root().string() + ", rectify_alpha: 1}").sequences.at(0);
  const auto whole = dataset::open_stereo_sequence(entry.path, {}, sequence_options(entry));
  const auto ref = open_study_sequence(entry, entry.path, {}, "/tmp/study.yaml");
  EXPECT_DOUBLE_EQ(ref.open_options.rectify_alpha, 1.0);
  entry.rectify_alpha = 0.0;
  const auto cropped = dataset::open_stereo_sequence(entry.path, {}, sequence_options(entry));
  // Barrel distortion: keeping every pixel needs a shorter rectified focal length.
  EXPECT_LT(whole.calibration.fx, cropped.calibration.fx - 1.0);
  EXPECT_DOUBLE_EQ(whole.options.rectify_alpha, 1.0);
}

// The truth's stamps are 7 ms after the frames': evo's 0.01 s pairs every frame, 5 ms none,
// and an offset of 7 ms (added to the frames' stamps) every frame again.
TEST(StudySequence, TheOffsetAndMaximumDifferenceDecideWhichGroundTruthPosesPair) {
  const TinyAsl asl(6, 0.007);
  const auto pairs_of = [&](const std::string& keys) {
    const auto study = parse("{path: " + asl.root().string() + keys + "}");
    const auto ref = open_study_sequence(study.sequences.at(0), study.sequences.at(0).path, {},
                                         "/tmp/study.yaml");
    EXPECT_TRUE(ref.ground_truth_stamped);
    const auto truth = traj::read_trajectory(*ref.ground_truth, traj::TrajectoryFormat::euroc);
    traj::Trajectory estimate;
    std::vector<std::size_t> frame_of;
    for (std::size_t i = 0; i < ref.frame_count(); ++i) {
      estimate.push_back(0.0, Eigen::Vector3d(0.1 * static_cast<double>(i), 0, 0),
                         Eigen::Quaterniond::Identity());
      frame_of.push_back(i);
    }
    return target::pair_with_ground_truth(truth, ref, estimate, frame_of).reference.size();
  };
  EXPECT_EQ(pairs_of(""), 6u);
  try {
    pairs_of(", ground_truth: {max_diff: 0.005}");
    ADD_FAILURE() << "paired";
  } catch (const InputError& e) {
    // The error names the ground truth and the study file's keys that would pair them.
    const std::string what = e.what();
    EXPECT_NE(what.find("state_groundtruth_estimate0/data.csv"), std::string::npos) << what;
    EXPECT_NE(what.find("no frame of sequence 'mh01' has a ground-truth pose within 0.005 s"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("ground_truth: {offset, max_diff}"), std::string::npos) << what;
  }
  EXPECT_EQ(pairs_of(", ground_truth: {offset: 0.007, max_diff: 0.005}"), 6u);
  // An offset that moves the frames half a frame away pairs none.
  EXPECT_THROW(pairs_of(", ground_truth: {offset: 0.025}"), InputError);
}

TEST(StudySequence, TheKeysAreRefusedOnASequenceThatIsNotAsl) {
  const TinyAsl asl(2);
  const auto kitti = asl.root() / "kitti";
  write_tiny_kitti(kitti, 1);
  for (const std::string keys : {"rectify_alpha: 0.5", "ground_truth: {max_diff: 0.02}"}) {
    const auto study = parse("{path: " + kitti.string() + ",\n         " + keys + "}");
    try {
      open_study_sequence(study.sequences.at(0), study.sequences.at(0).path, {}, "/tmp/study.yaml");
      FAIL() << keys << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), "/tmp/study.yaml");
      EXPECT_EQ(e.line(), 5u);
      const std::string what = e.what();
      EXPECT_NE(what.find("applies to ASL (EuRoC/TUM-VI) sequences only"), std::string::npos)
          << what;
      EXPECT_NE(what.find("kitti-odometry"), std::string::npos) << what;
    }
  }
  // Without them the KITTI sequence opens.
  const auto plain = parse("{path: " + kitti.string() + "}");
  EXPECT_EQ(open_study_sequence(plain.sequences.at(0), kitti, {}, "/tmp/study.yaml").total_frames,
            1u);
}

}  // namespace
}  // namespace slamtune::studyfile
