// The bundle-adjustment residual's analytic Jacobians against central differences (the pose is
// an increment on a reference pose, so the rotation part carries SO(3)'s left Jacobian), and the
// inline popcount the descriptor distance uses.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>

#include "vo/features.hpp"
#include "vo/reprojection_error.hpp"

using namespace slamtune::vo;

namespace {

const StereoCamera kCamera{718.856, 718.856, 607.19, 185.22, 0.537, 1241, 376};

struct Evaluation {
  std::array<double, 2> r{};
  std::array<double, 12> pose{};  // 2 x 6, row-major
  std::array<double, 6> point{};  // 2 x 3, row-major
};

Evaluation evaluate(const BundleCost& cost, const std::array<double, 6>& delta,
                    const std::array<double, 3>& point, bool jacobians) {
  Evaluation e;
  const double* parameters[] = {delta.data(), point.data()};
  double* j[] = {e.pose.data(), e.point.data()};
  EXPECT_TRUE(cost.Evaluate(parameters, e.r.data(), jacobians ? j : nullptr));
  return e;
}

void expect_jacobians_match(BundleCost::Rows rows, const std::array<double, 6>& delta) {
  PoseReference reference;
  reference.R0 =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1.0, -0.1).normalized()).toRotationMatrix();
  reference.t0 = Eigen::Vector3d(0.4, -0.2, 1.5);
  const std::array<double, 3> point{1.5, -0.8, 12.0};
  const Eigen::Vector3d pc =
      reference.R0 * Eigen::Vector3d(point[0], point[1], point[2]) + reference.t0;
  // An observation a couple of pixels off the projection, at pyramid level 1.
  const Observation obs{kCamera.project(pc).x() + 1.5, kCamera.project(pc).y() - 2.0,
                        kCamera.project_right(pc) + 0.7, 1.0 / 1.2};
  const BundleCost cost(kCamera, obs, reference, rows);
  const auto analytic = evaluate(cost, delta, point, true);
  const double h = 1e-6;
  for (std::size_t c = 0; c < 6; ++c) {
    auto plus = delta, minus = delta;
    plus[c] += h;
    minus[c] -= h;
    const auto rp = evaluate(cost, plus, point, false).r,
               rm = evaluate(cost, minus, point, false).r;
    for (std::size_t row = 0; row < 2; ++row)
      EXPECT_NEAR(analytic.pose[row * 6 + c], (rp[row] - rm[row]) / (2 * h), 1e-4)
          << "pose column " << c << " row " << row;
  }
  for (std::size_t c = 0; c < 3; ++c) {
    auto plus = point, minus = point;
    plus[c] += h;
    minus[c] -= h;
    const auto rp = evaluate(cost, delta, plus, false).r,
               rm = evaluate(cost, delta, minus, false).r;
    for (std::size_t row = 0; row < 2; ++row)
      EXPECT_NEAR(analytic.point[row * 3 + c], (rp[row] - rm[row]) / (2 * h), 1e-4)
          << "point column " << c << " row " << row;
  }
  if (rows == BundleCost::Rows::right) {
    EXPECT_EQ(analytic.r[1], 0.0);  // the padding row
    for (std::size_t c = 0; c < 6; ++c) EXPECT_EQ(analytic.pose[6 + c], 0.0);
  }
  // At the reference the residual is the whitened reprojection error of the observation.
  const auto at_reference = evaluate(cost, {}, point, false);
  if (rows == BundleCost::Rows::left) {
    EXPECT_NEAR(at_reference.r[0], -1.5 / 1.2, 1e-9);
    EXPECT_NEAR(at_reference.r[1], 2.0 / 1.2, 1e-9);
  } else {
    EXPECT_NEAR(at_reference.r[0], -0.7 / 1.2, 1e-9);
  }
}

}  // namespace

TEST(BundleCost, JacobiansMatchCentralDifferencesAtTheReference) {
  expect_jacobians_match(BundleCost::Rows::left, {});
  expect_jacobians_match(BundleCost::Rows::right, {});
}

TEST(BundleCost, JacobiansMatchCentralDifferencesAwayFromTheReference) {
  // A rotation increment of ~0.1 rad: there the left Jacobian differs visibly from identity.
  const std::array<double, 6> delta{0.05, -0.08, 0.03, 0.1, -0.05, 0.2};
  expect_jacobians_match(BundleCost::Rows::left, delta);
  expect_jacobians_match(BundleCost::Rows::right, delta);
}

TEST(BundleCost, ComposeIncrementAppliesTheRotationOnTheLeft) {
  PoseReference reference;
  reference.R0 = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).toRotationMatrix();
  reference.t0 = Eigen::Vector3d(1, 2, 3);
  const std::array<double, 6> delta{0.0, 0.0, 0.2, 0.5, 0.0, -1.0};
  const Eigen::Isometry3d pose = compose_increment(reference, delta.data());
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix() * reference.R0;
  EXPECT_LT((pose.linear() - expected).norm(), 1e-12);
  EXPECT_LT((pose.translation() - Eigen::Vector3d(1.5, 2, 2)).norm(), 1e-12);
}

TEST(DescriptorDistance, PopcountMatchesABitByBitCount) {
  std::mt19937_64 gen(5);
  for (int k = 0; k < 1000; ++k) {
    const std::uint64_t x = k < 3 ? std::array<std::uint64_t, 3>{0, ~0ull, 1ull << 63}[k] : gen();
    int expected = 0;
    for (int b = 0; b < 64; ++b) expected += static_cast<int>((x >> b) & 1u);
    ASSERT_EQ(popcount64(x), expected) << x;
  }
  const Descriptor a{~0ull, 0, 0xffull, 1}, b{0, 0, 0x0full, 1};
  EXPECT_EQ(descriptor_distance(a, b), 64 + 4);
  EXPECT_EQ(descriptor_distance(a, a), 0);
}
