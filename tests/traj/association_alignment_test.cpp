#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/input_error.hpp"
#include "traj/alignment.hpp"
#include "traj/association.hpp"
#include "traj/rpe.hpp"

namespace slamtune::traj {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

Trajectory stamped(const std::vector<double>& stamps) {
  Trajectory t;
  for (std::size_t i = 0; i < stamps.size(); ++i)
    t.push_back(stamps[i], Eigen::Vector3d(static_cast<double>(i), 0, 0),
                Eigen::Quaterniond::Identity());
  return t;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Association, ByIndexNeedsEqualCounts) {
  Trajectory a, b;
  for (int i = 0; i < 3; ++i) a.push_back(Eigen::Vector3d(i, 0, 0), Eigen::Quaterniond::Identity());
  b = a;
  const Association same = associate(a, b);
  EXPECT_TRUE(same.by_index);
  EXPECT_EQ(same.count, 3u);
  b.push_back(Eigen::Vector3d(9, 0, 0), Eigen::Quaterniond::Identity());
  EXPECT_THAT(error_of([&] { associate(a, b); }),
              HasSubstr("the reference has 3 poses and the estimate 4"));
}

TEST(Association, EvoNearestPartnerIsNotOneToOne) {
  // Estimate (shorter) queries; two estimate stamps share the nearest reference stamp 1.0.
  const Trajectory ref = stamped({0.0, 1.0, 2.0, 3.0, 4.0});
  const Trajectory est = stamped({0.996, 1.004, 2.02, 3.0});
  const Association a = associate(ref, est);
  EXPECT_FALSE(a.by_index);
  EXPECT_THAT(a.est, ElementsAre(0u, 1u, 3u));
  EXPECT_THAT(a.ref, ElementsAre(1u, 1u, 3u));  // 2.02 is 0.02 from 2.0 > 0.01: dropped
}

TEST(Association, EvoOffsetIsAddedToTheEstimate) {
  const Trajectory ref = stamped({10.0, 11.0, 12.0});
  const Trajectory est = stamped({0.0, 1.0, 2.0});
  EXPECT_THAT(error_of([&] { associate(ref, est); }), HasSubstr("no timestamps match"));
  const Association a = associate(ref, est, {.offset = 10.0});
  EXPECT_EQ(a.count, 3u);
  // The longer side is queried the other way round; the offset still applies to the estimate.
  const Trajectory longer_est = stamped({0.0, 0.5, 1.0, 1.5, 2.0});
  const Association b = associate(ref, longer_est, {.offset = 10.0});
  EXPECT_THAT(b.ref, ElementsAre(0u, 1u, 2u));
  EXPECT_THAT(b.est, ElementsAre(0u, 2u, 4u));
}

TEST(Association, TumGreedyOneToOne) {
  const Trajectory ref = stamped({0.0, 1.0, 2.0});
  const Trajectory est = stamped({0.995, 1.004, 2.03});
  const Association a = associate(ref, est, {.method = AssociationMethod::tum});
  // 1.004 (diff .004) wins ref 1.0 first; 0.995 then finds nothing left within 0.02.
  EXPECT_THAT(a.ref, ElementsAre(1u));
  EXPECT_THAT(a.est, ElementsAre(1u));
  const Association wide = associate(ref, est, {.method = AssociationMethod::tum, .max_diff = 1.2});
  // Candidates by difference: (1.0,1.004) .004, (0.0, 0.995) .995, (2.0,2.03) .03 ...
  EXPECT_THAT(wide.ref, ElementsAre(0u, 1u, 2u));
  EXPECT_THAT(wide.est, ElementsAre(0u, 1u, 2u));
}

TEST(Alignment, DegenerateCovarianceIsAnError) {
  Trajectory line, still;
  for (int i = 0; i < 10; ++i) {
    line.push_back(Eigen::Vector3d(i, 2.0 * i, -i), Eigen::Quaterniond::Identity());
    still.push_back(Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond::Identity());
  }
  const Association by_index = associate(line, line);
  EXPECT_THAT(error_of([&] { compute_alignment(line, line, by_index, AlignmentType::se3); }),
              HasSubstr("straight line"));
  EXPECT_THAT(error_of([&] { compute_alignment(still, still, by_index, AlignmentType::sim3); }),
              HasSubstr("degenerate position covariance"));
  const Trajectory two = line.slice(0, 2);
  EXPECT_THAT(
      error_of([&] { compute_alignment(two, two, associate(two, two), AlignmentType::se3); }),
      HasSubstr("at least 3 positions"));
  // Origin alignment and none need no covariance.
  EXPECT_NO_THROW(compute_alignment(line, line, by_index, AlignmentType::origin));
  EXPECT_NO_THROW(compute_alignment(line, line, by_index, AlignmentType::none));
}

TEST(Alignment, UmeyamaRecoversAKnownSimilarity) {
  std::vector<Eigen::Vector3d> source, target;
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(3, -1, 2);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p(std::cos(i), std::sin(0.5 * i), 0.1 * i * i);
    source.push_back(p);
    target.push_back(2.5 * r * p + t);
  }
  const UmeyamaResult sim3 = umeyama(source, target, true);
  EXPECT_NEAR(sim3.scale, 2.5, 1e-12);
  EXPECT_LT((sim3.rotation - r).norm(), 1e-12);
  EXPECT_LT((sim3.translation - t).norm(), 1e-11);
  const UmeyamaResult se3 = umeyama(source, target, false);
  EXPECT_EQ(se3.scale, 1.0);
  EXPECT_LT((se3.rotation - r).norm(), 1e-12);  // rotation is scale-independent
}

TEST(RpePairs, FramesAndMetres) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 11; ++i) p.emplace_back(static_cast<double>(i), 0, 0);  // 1 m apart
  using Pairs = IndexPairs;
  EXPECT_EQ(select_pairs(p, 3, DeltaUnit::frames, false, 0.1), (Pairs{{0, 3}, {3, 6}, {6, 9}}));
  EXPECT_EQ(select_pairs(p, 8, DeltaUnit::frames, true, 0.1), (Pairs{{0, 8}, {1, 9}, {2, 10}}));
  // Consecutive metres: ids where 3 m has been travelled since the last id: 3, 6, 9.
  EXPECT_EQ(select_pairs(p, 3.0, DeltaUnit::meters, false, 0.1), (Pairs{{3, 6}, {6, 9}}));
  // All pairs, metres: every i with a j at 8 m (+-10 %).
  EXPECT_EQ(select_pairs(p, 8.0, DeltaUnit::meters, true, 0.1), (Pairs{{0, 8}, {1, 9}, {2, 10}}));
  EXPECT_EQ(select_pairs(p, 8.4, DeltaUnit::meters, true, 0.1),
            (Pairs{{0, 8}, {1, 9}, {2, 10}}));  // 8 is 0.4 from 8.4, within 0.84
  EXPECT_THROW(select_pairs(p, 1.5, DeltaUnit::frames, false, 0.1), InputError);
  EXPECT_THROW(select_pairs(p, -1, DeltaUnit::meters, false, 0.1), InputError);
}

}  // namespace
}  // namespace slamtune::traj
