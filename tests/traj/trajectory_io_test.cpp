#include "traj/trajectory_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "test_files.hpp"

namespace slamtune::traj {
namespace {

using ::testing::HasSubstr;
using testing::scratch_dir;
using testing::write_file;

// The message of the InputError thrown by reading `file`, or "" when it reads fine.
std::string read_error(const std::filesystem::path& file,
                       TrajectoryFormat format = TrajectoryFormat::automatic) {
  try {
    read_trajectory(file, format, {}, [](const std::string&) {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryIo, ReadsTumWithCommentsWhitespaceAndCommas) {
  const auto dir = scratch_dir();
  const auto file = write_file(dir / "a.tum",
                               "# timestamp x y z qx qy qz qw\n"
                               "1.0 1 2 3 0 0 0 1\n"
                               "\n"
                               "2.5,\t4,5,6, 0,0,0,2\r\n"
                               "3.0 7 8 9 0 0 1 1\n");
  EXPECT_EQ(detect_format(file), TrajectoryFormat::tum);
  const Trajectory t = read_trajectory(file);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t.stamps, (std::vector<double>{1.0, 2.5, 3.0}));
  EXPECT_EQ(t.positions[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_DOUBLE_EQ(t.orientations[1].w(), 1.0);  // normalised from (0,0,0,2)
  EXPECT_NEAR(t.orientations[2].z(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(t.orientations[2].w(), std::sqrt(0.5), 1e-15);
}

TEST(TrajectoryIo, ReadsKittiAndReorthonormalises) {
  const auto dir = scratch_dir();
  // A rotation about z by 0.3 rad written with 7 digits: not exactly orthonormal.
  const auto file = write_file(dir / "a.txt",
                               "1 0 0 0 0 1 0 0 0 0 1 0\n"
                               "0.9553365 -0.2955202 0 1.5 0.2955202 0.9553365 0 -2 0 0 1 3\n");
  EXPECT_EQ(detect_format(file), TrajectoryFormat::kitti);
  const Trajectory t = read_trajectory(file);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_FALSE(t.has_stamps());
  EXPECT_EQ(t.positions[1], Eigen::Vector3d(1.5, -2, 3));
  const Eigen::Matrix3d r = t.orientations[1].toRotationMatrix();
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_NEAR(Eigen::AngleAxisd(t.orientations[1]).angle(), 0.3, 1e-6);
}

TEST(TrajectoryIo, KittiWithTimesFile) {
  const auto dir = scratch_dir();
  const auto poses = write_file(dir / "a.txt",
                                "1 0 0 0 0 1 0 0 0 0 1 0\n"
                                "1 0 0 1 0 1 0 0 0 0 1 0\n");
  const auto times = write_file(dir / "times.txt", "0.5\n1.5\n");
  const Trajectory t = read_trajectory(poses, TrajectoryFormat::automatic, times);
  EXPECT_EQ(t.stamps, (std::vector<double>{0.5, 1.5}));
  const auto few = write_file(dir / "few.txt", "0.5\n");
  try {
    read_trajectory(poses, TrajectoryFormat::kitti, few);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("1 timestamps for 2 poses"));
  }
}

TEST(TrajectoryIo, ReadsEurocCsv) {
  const auto dir = scratch_dir();
  const auto file = write_file(
      dir / "data.csv",
      "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],"
      "q_RS_z []\n"
      "1403636579758555392,4.688,-1.786,0.783,0.534,-0.153,-0.827,-0.082\n"
      "1403636579763555584,4.688,-1.786,0.787,0.534,-0.152,-0.827,-0.082\n");
  EXPECT_EQ(detect_format(file), TrajectoryFormat::euroc);
  const Trajectory t = read_trajectory(file);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.stamps[0], 1403636579758555392.0 / 1e9);
  const Eigen::Quaterniond expected =
      Eigen::Quaterniond(0.534, -0.153, -0.827, -0.082).normalized();
  EXPECT_NEAR(t.orientations[0].w(), expected.w(), 1e-15);
  EXPECT_NEAR(t.orientations[0].y(), expected.y(), 1e-15);
}

TEST(TrajectoryIo, WritesAndReadsBackTumAndKitti) {
  const auto dir = scratch_dir();
  Trajectory t;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d(1, 2, 3).normalized()));
    t.push_back(0.1 * i + 1e9, Eigen::Vector3d(i, 0.5 * i, -0.25 * i * i), q);
  }
  write_tum(t, dir / "t.tum");
  write_kitti(t, dir / "t.kitti");
  write_times(t, dir / "t.times");
  const Trajectory tum = read_trajectory(dir / "t.tum");
  const Trajectory kitti =
      read_trajectory(dir / "t.kitti", TrajectoryFormat::kitti, dir / "t.times");
  ASSERT_EQ(tum.size(), t.size());
  ASSERT_EQ(kitti.size(), t.size());
  EXPECT_EQ(tum.stamps, t.stamps);
  EXPECT_EQ(kitti.stamps, t.stamps);
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(tum.positions[i], t.positions[i]);
    EXPECT_EQ(kitti.positions[i], t.positions[i]);
    EXPECT_LT(tum.orientations[i].angularDistance(t.orientations[i]), 1e-14);
    EXPECT_LT(kitti.orientations[i].angularDistance(t.orientations[i]), 1e-14);
  }
}

TEST(TrajectoryIo, ParseFormat) {
  EXPECT_EQ(parse_format("KITTI"), TrajectoryFormat::kitti);
  EXPECT_EQ(parse_format("tum"), TrajectoryFormat::tum);
  EXPECT_EQ(parse_format("euroc"), TrajectoryFormat::euroc);
  EXPECT_EQ(parse_format("auto"), TrajectoryFormat::automatic);
  EXPECT_THROW(parse_format("bag", "--ref-format"), InputError);
}

// ---- one test per bad-input case: the message names the file and the line ----

TEST(TrajectoryIoBadInput, WrongColumnCount) {
  const auto dir = scratch_dir();
  const auto file = write_file(dir / "a.txt",
                               "1 0 0 0 0 1 0 0 0 0 1 0\n"
                               "1 0 0 0 0 1 0 0 0 0 1\n");
  EXPECT_THAT(read_error(file), HasSubstr("a.txt:2: 11 values on the line"));
  const auto tum = write_file(dir / "b.tum", "1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  EXPECT_THAT(read_error(tum, TrajectoryFormat::tum), HasSubstr("b.tum:2: 7 values"));
}

TEST(TrajectoryIoBadInput, TextWhereANumberBelongs) {
  const auto dir = scratch_dir();
  const auto file = write_file(dir / "a.tum",
                               "1 0 0 0 0 0 0 1\n"
                               "# fine\n"
                               "2 0 zero 0 0 0 0 1\n");
  const std::string message = read_error(file);
  EXPECT_THAT(message, HasSubstr("a.tum:3:"));
  EXPECT_THAT(message, HasSubstr("value 3 of the line, 'zero', is not a number"));
}

TEST(TrajectoryIoBadInput, NanAndInfinity) {
  const auto dir = scratch_dir();
  const auto nan = write_file(dir / "nan.tum", "1 0 0 0 0 0 0 1\n2 0 nan 0 0 0 0 1\n");
  EXPECT_THAT(read_error(nan), HasSubstr("nan.tum:2: value 3 of the line is 'nan'"));
  const auto inf = write_file(dir / "inf.txt", "1 0 0 -inf 0 1 0 0 0 0 1 0\n");
  EXPECT_THAT(read_error(inf), HasSubstr("inf.txt:1: value 4 of the line is '-inf'"));
}

TEST(TrajectoryIoBadInput, EmptyFile) {
  const auto dir = scratch_dir();
  const auto empty = write_file(dir / "empty.txt", "");
  EXPECT_THAT(read_error(empty), HasSubstr("empty.txt: no poses"));
  const auto comments = write_file(dir / "comments.tum", "# only a comment\n\n");
  EXPECT_THAT(read_error(comments, TrajectoryFormat::tum), HasSubstr("comments.tum: no poses"));
}

TEST(TrajectoryIoBadInput, TimestampsGoingBackwards) {
  const auto dir = scratch_dir();
  const auto file = write_file(dir / "a.tum",
                               "1 0 0 0 0 0 0 1\n"
                               "2 0 0 0 0 0 0 1\n"
                               "1.5 0 0 0 0 0 0 1\n");
  const std::string message = read_error(file);
  EXPECT_THAT(message, HasSubstr("a.tum:3: timestamp 1.5 is earlier than the previous one (2)"));
}

std::filesystem::path duplicated_stamps_file() {
  return write_file(scratch_dir() / "a.tum",
                    "1 0 0 0 0 0 0 1\n"
                    "2 5 0 0 0 0 0 1\n"
                    "2 6 0 0 0 0 0 1\n"
                    "3 0 0 0 0 0 0 1\n"
                    "3 7 0 0 0 0 0 1\n");
}

// evo keeps every pose of a duplicated stamp; so does slamtune by default, with a warning.
TEST(TrajectoryIoBadInput, DuplicatedTimestampsAreKeptAsEvoKeepsThemWithAWarning) {
  std::vector<std::string> warnings;
  const Trajectory t = read_trajectory(duplicated_stamps_file(), TrajectoryFormat::automatic, {},
                                       [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t.stamps, (std::vector<double>{1, 2, 2, 3, 3}));
  EXPECT_EQ(t.positions[2].x(), 6.0);
  EXPECT_EQ(t.positions[4].x(), 7.0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("2 poses repeat the previous pose's timestamp"));
  EXPECT_THAT(warnings[0], HasSubstr("first on line 3"));
  EXPECT_THAT(warnings[0], HasSubstr("--drop-duplicate-stamps"));
}

TEST(TrajectoryIoBadInput, DuplicatedTimestampsDroppedOnRequestKeepTheFirst) {
  std::vector<std::string> warnings;
  ReadOptions options;
  options.drop_duplicate_stamps = true;
  options.warn = [&](const std::string& w) { warnings.push_back(w); };
  const Trajectory t = read_trajectory(duplicated_stamps_file(), options);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t.positions[1].x(), 5.0);  // first pose of stamp 2 kept
  EXPECT_EQ(t.positions[2].x(), 0.0);  // first pose of stamp 3 kept
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("2 poses with a duplicated timestamp dropped"));
  EXPECT_THAT(warnings[0], HasSubstr("first on line 3"));
}

TEST(TrajectoryIoBadInput, ZeroQuaternion) {
  const auto dir = scratch_dir();
  const auto file = write_file(dir / "a.tum", "1 0 0 0 0 0 0 1\n2 1 1 1 0 0 0 0\n");
  EXPECT_THAT(read_error(file), HasSubstr("a.tum:2: the quaternion is zero"));
}

// A component near the largest double: its square overflows, so the norm must be computed
// without squaring it (fuzz_trajectory found the quaternion divided to zero, and the trajectory
// written could not be read back).
TEST(TrajectoryIo, AQuaternionWithAHugeComponentIsNormalisedToUnitLength) {
  const auto dir = scratch_dir();
  const auto file = write_file(dir / "h.tum", "1 0 0 0 0.5 0 0 -1.5e308\n");
  const Trajectory t = read_trajectory(file);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t.orientations[0].norm(), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(t.orientations[0].w()), 1.0, 1e-12);
}

TEST(TrajectoryIoBadInput, SingularKittiRotation) {
  const auto dir = scratch_dir();
  const auto file = write_file(dir / "a.txt", "0 0 0 0 0 0 0 0 0 0 0 0\n");
  EXPECT_THAT(read_error(file), HasSubstr("a.txt:1: the 3x3 rotation part is singular"));
}

// Positions-only reading keeps stamps and positions exactly as a full read, stores no
// orientation, and still rejects the rotations a full read rejects, on the same line.
std::string positions_only_error(const std::filesystem::path& file) {
  ReadOptions options;
  options.positions_only = true;
  options.warn = [](const std::string&) {};
  try {
    read_trajectory(file, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TrajectoryIo, PositionsOnlyKeepsStampsAndPositionsAndValidatesRotations) {
  const auto dir = scratch_dir();
  const auto tum = write_file(dir / "a.tum", "1.0 1 2 3 0 0 0 1\n2.5 4 5 6 0 0 1 1\n");
  const auto kitti = write_file(dir / "a.txt",
                                "1 0 0 0 0 1 0 0 0 0 1 0\n"
                                "0.9553365 -0.2955202 0 1.5 0.2955202 0.9553365 0 -2 0 0 1 3\n");
  for (const auto& file : {tum, kitti}) {
    ReadOptions options;
    options.positions_only = true;
    const Trajectory only = read_trajectory(file, options);
    const Trajectory full = read_trajectory(file);
    EXPECT_EQ(only.stamps, full.stamps);
    EXPECT_EQ(only.positions, full.positions);
    EXPECT_TRUE(only.orientations.empty());
    EXPECT_FALSE(only.has_orientations());
    EXPECT_TRUE(full.has_orientations());
    // Slicing keeps the trajectory consistent.
    const Trajectory first = only.slice(0, 1);
    EXPECT_EQ(first.size(), 1u);
    EXPECT_TRUE(first.orientations.empty());
  }
  const auto zero = write_file(dir / "z.tum", "1 0 0 0 0 0 0 1\n2 1 1 1 0 0 0 0\n");
  EXPECT_THAT(positions_only_error(zero), HasSubstr("z.tum:2: the quaternion is zero"));
  const auto singular = write_file(dir / "s.txt",
                                   "1 0 0 0 0 1 0 0 0 0 1 0\n"
                                   "-1 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_THAT(positions_only_error(singular),
              HasSubstr("s.txt:2: the 3x3 rotation part is singular or a reflection"));
}

TEST(TrajectoryIoBadInput, UndetectableFormat) {
  const auto dir = scratch_dir();
  const auto file = write_file(dir / "a.txt", "1 2 3 4 5\n");
  EXPECT_THAT(read_error(file), HasSubstr("a.txt:1: cannot tell the trajectory format"));
}

TEST(TrajectoryIoBadInput, MissingFile) {
  EXPECT_THAT(read_error("/nonexistent/x.txt"), HasSubstr("cannot open the file"));
}

TEST(TrajectoryIo, ReadsKitti00) {
  SLAMTUNE_REQUIRE_KITTI00();
  const auto dir = testing::kitti00_dir();
  const Trajectory gt = read_trajectory(dir / "KITTI_00_gt.txt", TrajectoryFormat::automatic,
                                        dir / "KITTI_00_gt_times.txt");
  const Trajectory orb = read_trajectory(dir / "KITTI_00_ORB.txt");
  EXPECT_EQ(gt.size(), 4541u);
  EXPECT_EQ(orb.size(), 4541u);
  EXPECT_TRUE(gt.has_stamps());
}

}  // namespace
}  // namespace slamtune::traj
