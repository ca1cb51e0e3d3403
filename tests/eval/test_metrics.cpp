#include "eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hvio::eval {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(Rmse, PerAxisAndNormByHand) {
  // x: sqrt((9 + 9) / 2) = 3, y: sqrt((0 + 16) / 2) = sqrt(8), norm: sqrt((9 + 25) / 2).
  const AxisRmse r = rmse({Vec3(3, 0, 0), Vec3(-3, 4, 0)});
  EXPECT_DOUBLE_EQ(r.x, 3.0);
  EXPECT_DOUBLE_EQ(r.y, std::sqrt(8.0));
  EXPECT_DOUBLE_EQ(r.z, 0.0);
  EXPECT_DOUBLE_EQ(r.norm, std::sqrt(17.0));
  EXPECT_THROW(rmse({}), std::invalid_argument);
}

TEST(Rmse, MaxAbsAndDistanceAlong) {
  EXPECT_TRUE(maxAbs({Vec3(1, -5, 0), Vec3(-2, 3, 0.5)}).isApprox(Vec3(2, 5, 0.5)));
  EXPECT_EQ(distanceAlong({Vec3(0, 0, 0), Vec3(3, 4, 0), Vec3(3, 4, 2)}),
            (std::vector<double>{0.0, 5.0, 7.0}));
  EXPECT_EQ(distanceAlong({Vec3(1, 1, 1)}), (std::vector<double>{0.0}));
  EXPECT_TRUE(distanceAlong({}).empty());
}

TEST(DistanceAlongNoisy, JitterAtRestIsNoDistanceAndAJumpIsCountedBetweenGroupMeans) {
  // +-2 cm of jitter around two rest points 1 m apart, sigma 1 cm, k = 3: within one group every
  // point is at most 4 cm (< 3 cm * sqrt(2) for the second point, < 3 cm * sqrt(1 + 1/m) later
  // since the running mean stays within 2 cm) from the mean, and the jump is 1 m. The means are
  // the rest points exactly (pairs of +-2 cm cancel), so the distance is 1 m, from the jump on.
  std::vector<Vec3> points;
  for (int i = 0; i < 20; ++i) {
    const double jitter = (i % 2 == 0 ? 0.02 : -0.02);
    points.push_back(Vec3(i < 10 ? 0.0 : 1.0, jitter, 0.0));
  }
  const std::vector<double> along = distanceAlongNoisy(points, std::vector<double>(20, 0.01), 3.0);
  for (int i = 0; i < 20; ++i) EXPECT_NEAR(along[i], i < 10 ? 0.0 : 1.0, 1e-12) << i;
  // Without the noise model (k = 0) every jitter counts: 19 steps of at least 4 cm.
  EXPECT_GT(distanceAlongNoisy(points, std::vector<double>(20, 0.01), 0.0).back(), 19 * 0.04);
  EXPECT_TRUE(distanceAlongNoisy({}, {}, 3.0).empty());
}

Mat3 fromEuler(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .matrix();
}

TEST(Euler, ZyxAnglesOfANedAttitude) {
  const Vec3 e = eulerNedDeg(fromEuler(10 * kDeg, -20 * kDeg, 170 * kDeg));
  EXPECT_NEAR(e.x(), 10.0, 1e-9);
  EXPECT_NEAR(e.y(), -20.0, 1e-9);
  EXPECT_NEAR(e.z(), 170.0, 1e-9);
}

TEST(Euler, ErrorIsWrappedAcrossPlusMinus180) {
  const Vec3 d =
      eulerErrorDeg(fromEuler(0, 0, 179 * kDeg), fromEuler(1 * kDeg, 0.5 * kDeg, -179 * kDeg));
  EXPECT_NEAR(d.x(), -1.0, 1e-9);
  EXPECT_NEAR(d.y(), -0.5, 1e-9);
  EXPECT_NEAR(d.z(), -2.0, 1e-9);  // 179 - (-179) = 358 = -2
}

PoseSeries line(double step, size_t n) {
  PoseSeries s;
  for (size_t i = 0; i < n; ++i) {
    s.p.push_back(Vec3(step * static_cast<double>(i), 0, 0));
    s.R.push_back(Mat3::Identity());
  }
  return s;
}

TEST(Rpe, ScaleErrorOnAStraightLine) {
  // Reference 1 m steps; the estimate is 10 % too long, so every 2 m segment is 0.2 m off and
  // the 11 samples give 9 pairs (i = 0..8, j = i + 2).
  const PoseSeries ref = line(1.0, 11);
  const PoseSeries est = line(1.1, 11);
  const std::vector<RpeSegment> r =
      relativePoseError(ref, est, distanceAlong(ref.p), true, {2.0, 20.0});
  ASSERT_EQ(r.size(), 1u);  // no pair spans 20 m
  EXPECT_EQ(r[0].pairs, 9u);
  EXPECT_NEAR(r[0].trans_rmse_m, 0.2, 1e-12);
  ASSERT_TRUE(r[0].rot_rmse_deg);
  EXPECT_NEAR(*r[0].rot_rmse_deg, 0.0, 1e-12);
  EXPECT_FALSE(relativePoseError(ref, est, distanceAlong(ref.p), false, {2.0})[0].rot_rmse_deg);
}

TEST(Rpe, ConstantYawRateErrorGivesTheSameRotationErrorPerSegment) {
  // 0.01 rad of yaw error per 1 m: a 3 m segment is 0.03 rad off, whatever its start.
  const PoseSeries ref = line(1.0, 11);
  PoseSeries est = ref;
  for (size_t i = 0; i < est.R.size(); ++i) {
    est.R[i] = Eigen::AngleAxisd(0.01 * static_cast<double>(i), Vec3::UnitZ()).matrix();
  }
  const std::vector<RpeSegment> r = relativePoseError(ref, est, distanceAlong(ref.p), true, {3.0});
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].pairs, 8u);
  EXPECT_NEAR(*r[0].rot_rmse_deg, 0.03 / kDeg, 1e-9);
}

TEST(Rpe, TranslationErrorIsExpressedInTheStartFrame) {
  // Same relative motion seen in rotated frames is no error (a global yaw offset).
  const PoseSeries ref = line(1.0, 6);
  PoseSeries est;
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3::UnitZ()).matrix();
  for (size_t i = 0; i < ref.p.size(); ++i) {
    est.p.push_back(R * ref.p[i]);
    est.R.push_back(R);
  }
  const std::vector<RpeSegment> r = relativePoseError(ref, est, distanceAlong(ref.p), true, {1.0});
  EXPECT_NEAR(r[0].trans_rmse_m, 0.0, 1e-12);
  EXPECT_NEAR(*r[0].rot_rmse_deg, 0.0, 1e-9);
}

TEST(Rpe, DefaultSegmentsAreTenToFiftyPercent) {
  EXPECT_EQ(defaultRpeSegments(100.0), (std::vector<double>{10, 20, 30, 40, 50}));
  // 3, 6, 9, 12, 15 cm round to 0.0 (dropped), 0.1, 0.1, 0.1, 0.2 (duplicates dropped).
  EXPECT_EQ(defaultRpeSegments(0.3), (std::vector<double>{0.1, 0.2}));
  EXPECT_TRUE(defaultRpeSegments(0.0).empty());
}

}  // namespace
}  // namespace hvio::eval
