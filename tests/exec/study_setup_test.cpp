// A study's ASL keys (rectify_alpha, ground_truth: {offset, max_diff}) reach every run: the
// study's setup on this machine and on a worker that mounts the files elsewhere (--path-map, as
// `slamtune worker` and a Slurm task prepare the study), the run a stored run resolves to, the
// stvo program's command line, ORB-SLAM2's stereo_euroc settings and the scoring.
#include "exec/study_setup.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "../studyfile/tiny_sequences.hpp"
#include "../target/fixture.hpp"
#include "core/input_error.hpp"
#include "target/orbslam2_euroc.hpp"
#include "target/run_scoring.hpp"

namespace slamtune::exec {
namespace {

using slamtune::testing::program;
using slamtune::testing::TempDir;
using slamtune::testing::TinyAsl;

// fake_stvo "tracks" by copying poses.txt beside the sequence: one pose per frame.
void write_kitti_poses(const std::filesystem::path& folder, int frames) {
  std::ofstream poses(folder / "poses.txt");
  for (int i = 0; i < frames; ++i)
    poses << "1 0 0 " << 0.1 * i << " 0 1 0 " << 0.02 * i * i << " 0 0 1 " << 0.01 * i << "\n";
}

std::string study_text(const std::string& target, const std::string& sequence_keys,
                       const std::filesystem::path& asl) {
  return "study: asl\n"
         "target: " +
         target +
         "\n"
         "sequences:\n"
         "  mh01: {path: " +
         asl.string() + ", frames: \"1:5\",\n" + "         " + sequence_keys +
         "}\n"
         "steps:\n"
         "  - baseline: {sequences: [mh01], repeats: 2}\n";
}

studyfile::StudyFile write_study(const TempDir& dir, const std::string& text) {
  std::ofstream(dir / "study.yaml") << text;
  return studyfile::load_study_file(dir / "study.yaml");
}

std::string stvo_target() {
  return "{kind: stvo, executable: " + program("fake_stvo").string() + ", timeout: 30s}";
}

void expect_keys(const target::SequenceRef& ref) {
  EXPECT_DOUBLE_EQ(ref.open_options.rectify_alpha, 0.5);
  EXPECT_DOUBLE_EQ(ref.ground_truth_association.offset, 0.007);
  EXPECT_DOUBLE_EQ(ref.ground_truth_association.max_diff, 0.005);
  EXPECT_TRUE(ref.ground_truth_stamped);
  EXPECT_EQ(ref.first_frame, 1u);
  EXPECT_EQ(ref.end_frame, 5u);
}

TEST(StudySetup, AnAslSequencesKeysReachTheRunHereAndOnAWorker) {
  const TempDir dir;
  const TinyAsl asl(6, 0.007);  // the truth 7 ms after the frames
  write_kitti_poses(asl.root(), 6);
  const auto file = write_study(
      dir,
      study_text(stvo_target(),
                 "rectify_alpha: 0.5, ground_truth: {offset: 0.007, max_diff: 0.005}", asl.root()));
  const PreparedStudy local = prepare_study(file);
  expect_keys(local.sequences.at("mh01"));

  // A worker that sees the sequence under another path prepares the study from the same file.
  std::filesystem::create_directory_symlink(asl.root(), dir / "mounted");
  PathMap paths;
  paths.add(asl.root().string() + "=" + (dir / "mounted").string());
  const PreparedStudy worker = prepare_study(file, paths);
  expect_keys(worker.sequences.at("mh01"));
  EXPECT_EQ(worker.sequences.at("mh01").path, dir / "mounted");

  // A stored run resolves to the sequence with the keys (a multi-fidelity prefix too).
  storage::RunRecord run;
  run.spec.sequence = "mh01";
  run.spec.first_frame = 1;
  run.spec.end_frame = 4;
  const RunContext context = resolve_run(worker, run, storage::TrialRecord{});
  EXPECT_DOUBLE_EQ(context.sequence.open_options.rectify_alpha, 0.5);
  EXPECT_DOUBLE_EQ(context.sequence.ground_truth_association.offset, 0.007);
  EXPECT_DOUBLE_EQ(context.sequence.ground_truth_association.max_diff, 0.005);

  // stvo is told the alpha on its command line; the offset and maximum difference pair every
  // frame with the truth 7 ms later (without the offset, 5 ms would pair none).
  for (const PreparedStudy* prepared : {&local, &worker}) {
    const auto& sequence = prepared->sequences.at("mh01");
    target::RunOptions options;
    options.workdir = dir / (prepared == &local ? "run-local" : "run-worker");
    auto result = prepared->target->run({}, sequence, options);
    ASSERT_EQ(result.outcome, target::Outcome::ok) << result.cause << result.stderr_tail;
    EXPECT_DOUBLE_EQ(result.target_stats.at("rectify_alpha").get<double>(), 0.5);
    target::GroundTruthCache truths;
    target::score_run(result, sequence, truths);
    EXPECT_EQ(result.metrics.at("ate_n").get<std::size_t>(), 4u) << result.metrics.dump();
    auto unshifted = sequence;
    unshifted.ground_truth_association.offset = 0.0;
    auto again = prepared->target->run({}, unshifted, options);
    EXPECT_THROW(target::score_run(again, unshifted, truths), InputError);
  }
}

TEST(StudySetup, AKittiSequenceWithAnAslKeyIsRefusedWithTheStudyFilesLine) {
  const TempDir dir;
  testing::write_tiny_kitti(dir / "kitti", 6);
  const auto file =
      write_study(dir, study_text(stvo_target(), "ground_truth: {max_diff: 0.02}", dir / "kitti"));
  try {
    prepare_study(file);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), (dir / "study.yaml").string());
    EXPECT_EQ(e.line(), 5u);
    EXPECT_NE(std::string(e.what()).find(
                  "sequence 'mh01': 'ground_truth' applies to ASL (EuRoC/TUM-VI) sequences only"),
              std::string::npos)
        << e.what();
  }
}

TEST(StudySetup, ACommandThatCannotPassTheAlphaIsRefused) {
  const TempDir dir;
  const TinyAsl asl(6);
  const std::string fake = program("fake_stvo").string();
  const std::string silent = "{kind: command, executable: " + fake +
                             ", command: ['{executable}', --sequence, '{sequence}', --output, "
                             "'{output}']}";
  try {
    prepare_study(write_study(dir, study_text(silent, "rectify_alpha: 0.5", asl.root())));
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 5u);
    EXPECT_NE(std::string(e.what()).find("rectify_alpha cannot reach the target"),
              std::string::npos)
        << e.what();
  }
  // The same command passing {rectify_alpha} gets it.
  write_kitti_poses(asl.root(), 6);
  const std::string passing =
      "{kind: command, executable: " + fake +
      ", command: ['{executable}', --sequence, '{sequence}', --frames, '{frames}', "
      "--rectify-alpha, '{rectify_alpha}', --output, '{output}', --stats, '{stats}']}";
  const auto prepared =
      prepare_study(write_study(dir, study_text(passing, "rectify_alpha: 0.5", asl.root())));
  target::RunOptions options;
  options.workdir = dir / "run";
  const auto result = prepared.target->run({}, prepared.sequences.at("mh01"), options);
  ASSERT_EQ(result.outcome, target::Outcome::ok) << result.cause << result.stderr_tail;
  EXPECT_DOUBLE_EQ(result.target_stats.at("rectify_alpha").get<double>(), 0.5);
}

// ORB-SLAM2's stereo_euroc rectifies with the settings' LEFT/RIGHT matrices: they are those of
// the study's alpha, and another alpha gives other projections.
TEST(StudySetup, OrbSlam2sEurocSettingsUseTheStudysAlpha) {
  const TempDir dir;
  const TinyAsl asl(6);
  const std::string settings = "%YAML:1.0\nORBextractor.nFeatures: 1000\n";
  std::ofstream(dir / "EuRoC.yaml") << settings;
  std::ofstream(dir / "ORBvoc.txt") << "vocabulary";
  // The program cannot start: the run's settings are written before it would.
  const std::string orb = "{kind: orbslam2, executable: " + (dir / "no-such-program").string() +
                          ", vocabulary: ORBvoc.txt, settings: {template: EuRoC.yaml}}";
  std::map<double, std::string> written;
  for (const double alpha : {0.0, 1.0}) {
    const auto prepared = prepare_study(
        write_study(dir, study_text(orb, "rectify_alpha: " + std::to_string(alpha), asl.root())));
    target::RunOptions options;
    options.workdir = dir / ("run-" + std::to_string(alpha));
    prepared.target->run({}, prepared.sequences.at("mh01"), options);
    written[alpha] = target::read_text_file(options.workdir / "settings.yaml");
    dataset::SequenceOptions by_hand;
    by_hand.rectify_alpha = alpha;
    const auto sequence =
        dataset::open_stereo_sequence(asl.root(), dataset::FrameRangeSpec{1, 5}, by_hand);
    EXPECT_EQ(written[alpha], target::orbslam2_euroc_settings(settings, sequence)) << alpha;
  }
  EXPECT_NE(written[0.0].substr(written[0.0].find("LEFT.P")),
            written[1.0].substr(written[1.0].find("LEFT.P")));
}

}  // namespace
}  // namespace slamtune::exec
