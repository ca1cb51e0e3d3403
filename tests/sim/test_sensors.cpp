#include <cmath>

#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>

#include "sim/sensor_models.h"

namespace hvio::sim {
namespace {

constexpr double kTestGravityMps2 = 9.79;  // any: the simulator takes gravity as a parameter

TrajectoryPoint movingTruth(double t) {
  TrajectoryPoint p;
  p.p_w_b = Vec3(35.0 * t, -12.0 * t, 3.0 + 20.0 * t);
  p.q_w_b = Quat(Eigen::AngleAxisd(0.7 * t, Vec3(0.2, -0.4, 1.0).normalized()));
  return p;
}

TEST(Rtk, RoundTripThroughGeographicLibWithinAMillimetre) {
  RtkParams params;
  params.noise = false;
  params.origin_latitude_deg = -33.9;  // southern and western hemisphere too
  params.origin_longitude_deg = -70.6;
  params.origin_altitude_m = 520.0;
  RtkSimulator rtk(params, 3);
  const GeographicLib::LocalCartesian enu(params.origin_latitude_deg, params.origin_longitude_deg,
                                          params.origin_altitude_m);
  for (double t = 0.0; t < 10.0; t += 0.7) {
    const TrajectoryPoint truth = movingTruth(t);
    const RtkSample sample = rtk.measure(1000, truth);
    EXPECT_EQ(sample.fix, 4);
    Vec3 p_w;
    enu.Forward(sample.latitude_deg, sample.longitude_deg, sample.altitude_m, p_w.x(), p_w.y(),
                p_w.z());
    const Vec3 p_w_antenna = truth.p_w_b + truth.q_w_b * params.p_b_antenna_m;
    EXPECT_LT((p_w - p_w_antenna).norm(), 1e-3) << t;
  }
}

TEST(Rtk, NoiseHasTheStatedStandardDeviations) {
  RtkParams params;
  RtkSimulator rtk(params, 5);
  const GeographicLib::LocalCartesian enu(params.origin_latitude_deg, params.origin_longitude_deg,
                                          params.origin_altitude_m);
  const TrajectoryPoint truth = movingTruth(0.0);
  const Vec3 p_true = truth.p_w_b + truth.q_w_b * params.p_b_antenna_m;
  const int n = 20000;
  Vec3 sum_sq = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const RtkSample s = rtk.measure(i, truth);
    Vec3 p;
    enu.Forward(s.latitude_deg, s.longitude_deg, s.altitude_m, p.x(), p.y(), p.z());
    sum_sq += (p - p_true).cwiseAbs2();
    EXPECT_EQ(s.std_enu_m, Vec3(0.01, 0.01, 0.02));
  }
  // 20000 samples estimate a standard deviation to 0.5 % (1 sigma); 3 % is 6 sigma.
  const Vec3 sigma = (sum_sq / n).cwiseSqrt();
  EXPECT_NEAR(sigma.x(), 0.01, 3e-4);
  EXPECT_NEAR(sigma.y(), 0.01, 3e-4);
  EXPECT_NEAR(sigma.z(), 0.02, 6e-4);
}

TEST(Imu, DiscreteNoiseIsTheDensityTimesSqrtRateAndBiasesWalk) {
  ImuParams params;
  params.rate_hz = 400.0;
  ImuSimulator imu(params, kTestGravityMps2, 9);
  TrajectoryPoint still;
  const int n = 40000;
  Vec3 gyro_sq = Vec3::Zero(), accel_sq = Vec3::Zero();
  Vec3 step_sq = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 bias_g = imu.gyroBias(), bias_a = imu.accelBias();
    const ImuSample s = imu.measure(i, still);
    gyro_sq += (s.w_b_radps - bias_g).cwiseAbs2();
    accel_sq += (s.a_b_mps2 - bias_a - Vec3(0, 0, kTestGravityMps2)).cwiseAbs2();
    step_sq += (imu.gyroBias() - bias_g).cwiseAbs2();
  }
  // sigma_d = density * sqrt(rate) for the white noise, random_walk / sqrt(rate) per step of
  // the bias; 40000 samples estimate each to 0.35 %, the 3 % bound is over 8 sigma.
  const double sqrt_rate = std::sqrt(params.rate_hz);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(std::sqrt(gyro_sq[k] / n), params.gyro_noise_density * sqrt_rate,
                0.03 * params.gyro_noise_density * sqrt_rate);
    EXPECT_NEAR(std::sqrt(accel_sq[k] / n), params.accel_noise_density * sqrt_rate,
                0.03 * params.accel_noise_density * sqrt_rate);
    EXPECT_NEAR(std::sqrt(step_sq[k] / n), params.gyro_random_walk / sqrt_rate,
                0.03 * params.gyro_random_walk / sqrt_rate);
  }
}

TEST(Imu, NoiseFreeMeasuresTruthPlusConstantInitialBias) {
  ImuParams params;
  params.noise = false;
  ImuSimulator imu(params, kTestGravityMps2, 1);
  const TrajectoryPoint truth = movingTruth(1.3);
  for (int i = 0; i < 3; ++i) {
    const ImuSample s = imu.measure(i, truth);
    EXPECT_LT((s.w_b_radps - truth.w_b_radps - params.gyro_bias0_radps).norm(), 1e-15);
    EXPECT_LT((s.a_b_mps2 - truth.specificForce(kTestGravityMps2) - params.accel_bias0_mps2).norm(),
              1e-12);
  }
  EXPECT_GT(params.gyro_bias0_radps.norm(), 0.0);
  EXPECT_GT(params.accel_bias0_mps2.norm(), 0.0);
}

TEST(Imu, ModelPresets) {
  ImuParams params;
  ASSERT_TRUE(applyImuModel("adis16448", &params));
  EXPECT_DOUBLE_EQ(params.gyro_noise_density, 1.6968e-4);
  EXPECT_DOUBLE_EQ(params.accel_random_walk, 3.0e-3);
  ASSERT_TRUE(applyImuModel("consumer_mems", &params));
  EXPECT_DOUBLE_EQ(params.gyro_noise_density, ImuParams{}.gyro_noise_density);
  EXPECT_FALSE(applyImuModel("tactical", &params));
}

}  // namespace
}  // namespace hvio::sim
