// IMU-only propagation and static alignment: exactness on noise-free data, alignment of roll,
// pitch, yaw = 0 and the gyro bias, the rest detector, and the dead-reckoning drift over 5 s
// with the default noise densities.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/lie.h"
#include "imu/analytic_trajectory.h"
#include "imu/noisy_imu.h"
#include "imu/propagation.h"
#include "imu/static_alignment.h"

namespace hvio::imu {
namespace {

constexpr int64_t kT0Ns = 1'000'000'000'000'000;
constexpr double kRateHz = 200.0;

// The world of the alignment (origin at the start, yaw 0) seen from the truth's world.
Mat3 alignedFromTruth(const StaticAlignment& a) {
  return a.state.q_w_b.toRotationMatrix() *
         test::AnalyticTrajectory::startAttitude().toRotationMatrix().transpose();
}

// Its yaw part only: comparing in this frame leaves the alignment's tilt error in the drift.
Mat3 yawOnly(const Mat3& M) {
  return Eigen::AngleAxisd(std::atan2(M(1, 0), M(0, 0)), Vec3::UnitZ()).toRotationMatrix();
}

// The alignment of the samples' first second, and *end: the dead reckoning from it to the last.
StaticAlignment alignAndDeadReckon(const std::vector<ImuSample>& s, NavState* end) {
  StaticAligner aligner{ImuParams()};
  size_t k = 0;
  while (!aligner.add(s[k])) ++k;
  const StaticAlignment a = aligner.align();
  ImuPropagator prop(a.state, s.front(), Vec3(0, 0, -9.81));
  for (size_t n = 1; n < s.size(); ++n) prop.propagate(s[n]);
  *end = prop.state();
  return a;
}

TEST(ImuPropagator, FollowsANoiseFreeTrajectory) {
  const test::AnalyticTrajectory traj;
  const std::vector<ImuSample> s = traj.samples(0.0, 5.0, kRateHz, kT0Ns);
  ImuPropagator prop(traj.state(0.0, kT0Ns), s.front(), traj.gravity());
  for (size_t k = 1; k < s.size(); ++k) prop.propagate(s[k]);
  const NavState& end = prop.state();
  EXPECT_EQ(end.t_ns, s.back().t_ns);
  // Mid-point rule at 200 Hz: attitude error ~T dt^2/12 |w''| ~ 1e-5 rad after 5 s; through
  // gravity it turns into ~g * 1e-5 * T^2 / 2 ~ 1e-3 m. Bounds: 3x.
  EXPECT_LT(logQuat(traj.attitude(5.0).conjugate() * end.q_w_b).norm(), 3e-5);
  EXPECT_LT((end.v_w_b - traj.velocity(5.0)).norm(), 2e-3);
  EXPECT_LT((end.p_w_b - traj.position(5.0)).norm(), 3e-3);
}

TEST(ImuPropagator, InterpolatesAndRejectsOldSamples) {
  ImuSample a;
  a.t_ns = 100;
  a.w_b_radps = Vec3(1, 2, 3);
  ImuSample b;
  b.t_ns = 300;
  b.w_b_radps = Vec3(3, 2, 1);
  const ImuSample mid = interpolateImu(a, b, 150);
  EXPECT_EQ(mid.t_ns, 150);
  EXPECT_LT((mid.w_b_radps - Vec3(1.5, 2, 2.5)).norm(), 1e-12);
  ImuPropagator prop(NavState(), b, Vec3(0, 0, -9.81));
  EXPECT_THROW(prop.propagate(a), std::invalid_argument);
}

TEST(StaticAlignment, RecoversTiltGyroBiasAndZeroYaw) {
  const test::AnalyticTrajectory traj;
  const Vec3 bias_gyro(0.004, -0.002, 0.003);
  const Vec3 bias_accel(0, 0, 0.05);
  const std::vector<ImuSample> rest = test::addImuNoise(traj.samples(-1.0, 0.0, kRateHz, kT0Ns),
                                                        ImuCalibration(), bias_gyro, bias_accel, 3);
  StaticAligner aligner{ImuParams()};
  bool ready = false;
  for (const ImuSample& s : rest) ready = aligner.add(s);
  ASSERT_TRUE(ready);
  const StaticAlignment a = aligner.align();
  EXPECT_TRUE(a.at_rest);
  EXPECT_EQ(a.state.t_ns, kT0Ns);
  EXPECT_EQ(a.state.p_w_b, Vec3::Zero());
  EXPECT_EQ(a.state.v_w_b, Vec3::Zero());
  // Gyro bias: the mean of 200 samples of std 1.7e-4 / sqrt(5 ms) = 2.4e-3 rad/s is good to
  // 1.7e-4 (1 sigma); 1e-3 is 6 sigma.
  EXPECT_LT((a.state.bias_gyro_radps - bias_gyro).norm(), 1e-3);
  // Tilt: the aligned world differs from the truth's only by a rotation about the vertical (to
  // the accelerometer's mean noise, 2e-3 / sqrt(1 s) / g = 2e-4 rad; bound 1e-3).
  const Mat3 M = alignedFromTruth(a);
  EXPECT_LT((M * Vec3::UnitZ() - Vec3::UnitZ()).norm(), 1e-3);
  // Yaw 0: the body x axis has no component along world y.
  const Mat3 R = a.state.q_w_b.toRotationMatrix();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.0, 1e-12);
  // The accelerometer bias along gravity (its magnitude error) is observable at rest.
  EXPECT_NEAR((a.state.q_w_b * a.state.bias_accel_mps2).z(), (traj.attitude(0.0) * bias_accel).z(),
              5e-3);
}

TEST(StaticAlignment, FlagsAStartThatIsNotAtRest) {
  const test::AnalyticTrajectory traj;
  StaticAligner aligner{ImuParams()};
  for (const ImuSample& s : traj.samples(0.0, 1.0, kRateHz, kT0Ns)) aligner.add(s);
  EXPECT_FALSE(aligner.align().at_rest);
  EXPECT_THROW(StaticAligner{ImuParams()}.align(), std::logic_error);
}

TEST(ImuOnly, DeadReckoningDriftOverFiveSeconds) {
  const test::AnalyticTrajectory traj;
  const ImuCalibration noise;  // default densities (EuRoC-like ADIS16448)
  const std::vector<ImuSample> clean = traj.samples(-1.0, 5.0, kRateHz, kT0Ns);
  double sum_sq = 0.0;
  double worst = 0.0;
  constexpr int kSeeds = 8;
  for (int seed = 0; seed < kSeeds; ++seed) {
    const std::vector<ImuSample> s = test::addImuNoise(
        clean, noise, Vec3(0.003, -0.002, 0.001), Vec3(0, 0, 0.03), static_cast<unsigned>(seed));
    NavState end;
    const StaticAlignment a = alignAndDeadReckon(s, &end);
    const Vec3 truth = yawOnly(alignedFromTruth(a)) * traj.position(5.0);
    const double drift = (end.p_w_b - truth).norm();
    sum_sq += drift * drift;
    worst = std::max(worst, drift);
  }
  const double rms = std::sqrt(sum_sq / kSeeds);
  std::printf(
      "IMU-only drift after 5 s (1 s alignment, default noise, %d seeds): rms %.3f m, "
      "worst %.3f m\n",
      kSeeds, rms, worst);
  // Noise budget of the position error after T = 5 s (per axis, 1 sigma): accelerometer white
  // noise 2e-3 * T^1.5 / sqrt(3) = 0.013 m; its random walk 3e-3 * T^2.5 / sqrt(20) = 0.037 m;
  // gyro white noise through gravity 9.81 * 1.7e-4 * T^2.5 / sqrt(20) = 0.021 m; the alignment's
  // tilt error 2e-4 rad * g T^2 / 2 = 0.025 m and gyro-bias error 1.7e-4 * g T^3 / 6 = 0.035 m.
  // Together ~0.065 m per axis, ~0.11 m in 3-D: the rms must stay below 0.3 m (3x), every seed
  // below 0.6 m.
  EXPECT_LT(rms, 0.3);
  EXPECT_LT(worst, 0.6);
}

// The dead reckoning's velocity deviation of deadReckoningVelocitySigmaMps against Monte Carlo:
// at rest (the truth's velocity is zero in any world), 1 s of alignment, 5 s of dead reckoning.
TEST(ImuOnly, VelocitySigmaMatchesMonteCarlo) {
  const ImuCalibration noise;
  const Quat q_w_b = expQuat(Vec3(0.05, -0.03, 0.4));
  std::vector<ImuSample> clean;
  for (int k = 0; k <= 5 * static_cast<int>(kRateHz); ++k) {
    ImuSample s;
    s.t_ns = kT0Ns + secondsToNs(k / kRateHz);
    s.a_b_mps2 = q_w_b.conjugate() * Vec3(0, 0, 9.81);
    clean.push_back(s);
  }
  constexpr int kSeeds = 300;
  Vec3 sum_sq = Vec3::Zero();
  Vec3 predicted = Vec3::Zero();
  for (int seed = 0; seed < kSeeds; ++seed) {
    const std::vector<ImuSample> s = test::addImuNoise(
        clean, noise, Vec3(0.003, -0.002, 0.001), Vec3(0.02, 0, 0.03), static_cast<unsigned>(seed));
    NavState end;
    const StaticAlignment a = alignAndDeadReckon(s, &end);
    sum_sq += end.v_w_b.cwiseAbs2();
    predicted = deadReckoningVelocitySigmaMps(a, noise, 9.81, s.back().t_ns);
  }
  const Vec3 rms = (sum_sq / kSeeds).cwiseSqrt();
  std::printf(
      "dead-reckoning velocity after 5 s, %d seeds: rms %.4f %.4f %.4f, predicted %.4f "
      "%.4f %.4f m/s\n",
      kSeeds, rms.x(), rms.y(), rms.z(), predicted.x(), predicted.y(), predicted.z());
  // 300 seeds estimate a deviation to ~4 % (1 sigma); the model is first order (the rest's noise
  // is taken as absorbed by the means). Bounds: 25 %.
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_GT(rms(axis), 0.75 * predicted(axis)) << axis;
    EXPECT_LT(rms(axis), 1.25 * predicted(axis)) << axis;
  }
}

}  // namespace
}  // namespace hvio::imu
