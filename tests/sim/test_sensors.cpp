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

// The receiver with white noise only: no correlated error, episodes, dropouts or latency.
RtkParams whiteNoiseOnly() {
  RtkParams p;
  p.correlated_sigma_horizontal_m = p.correlated_sigma_vertical_m = 0.0;
  p.latency_s = 0.0;
  p.float_episodes.episodes_per_min = 0.0;
  p.single_episodes.episodes_per_min = 0.0;
  p.dropouts.episodes_per_min = 0.0;
  return p;
}

// ENU position of a row (relative to the simulator's origin).
Vec3 enuOf(const RtkParams& params, const RtkSample& s) {
  const GeographicLib::LocalCartesian enu(params.origin_latitude_deg, params.origin_longitude_deg,
                                          params.origin_altitude_m);
  Vec3 p;
  enu.Forward(s.latitude_deg, s.longitude_deg, s.altitude_m, p.x(), p.y(), p.z());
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
    const RtkSample sample = rtk.measure(1000, truth).value();
    EXPECT_EQ(sample.fix, 4);
    EXPECT_EQ(sample.t_ns, 1000);  // no latency
    Vec3 p_w;
    enu.Forward(sample.latitude_deg, sample.longitude_deg, sample.altitude_m, p_w.x(), p_w.y(),
                p_w.z());
    const Vec3 p_w_antenna = truth.p_w_b + truth.q_w_b * params.p_b_antenna_m;
    EXPECT_LT((p_w - p_w_antenna).norm(), 1e-3) << t;
  }
}

TEST(Rtk, NoiseHasTheStatedStandardDeviations) {
  const RtkParams params = whiteNoiseOnly();
  RtkSimulator rtk(params, 5);
  const GeographicLib::LocalCartesian enu(params.origin_latitude_deg, params.origin_longitude_deg,
                                          params.origin_altitude_m);
  const TrajectoryPoint truth = movingTruth(0.0);
  const Vec3 p_true = truth.p_w_b + truth.q_w_b * params.p_b_antenna_m;
  const int n = 20000;
  Vec3 sum_sq = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const RtkSample s = rtk.measure(i, truth).value();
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

// The correlated error has a random stream of its own, so the difference between a receiver with
// it and one without, same seed, is the Gauss-Markov error alone: its standard deviation is
// sigma_c and its autocorrelation exp(-lag / time_s).
TEST(Rtk, WithTheQuirksOffTheRowsAreWhiteNoiseOnly) {
  const RtkParams white = whiteNoiseOnly();
  RtkParams correlated = white;
  correlated.correlated_sigma_horizontal_m = 0.01;
  correlated.correlated_sigma_vertical_m = 0.02;
  correlated.correlated_time_s = 2.0;  // 20 rows at 10 Hz
  RtkSimulator a(white, 7), b(correlated, 7);
  const TrajectoryPoint truth = movingTruth(0.0);
  const int n = 200000, lag = 20;
  std::vector<Vec3> d;
  for (int i = 0; i < n; ++i) {
    const RtkSample sa = a.measure(i, truth).value(), sb = b.measure(i, truth).value();
    d.push_back(enuOf(white, sb) - enuOf(white, sa));
    EXPECT_EQ(sa.std_enu_m, Vec3(0.01, 0.01, 0.02));
  }
  Vec3 var = Vec3::Zero(), cov = Vec3::Zero();
  for (int i = 0; i + lag < n; ++i) {
    var += d[i].cwiseAbs2();
    cov += d[i].cwiseProduct(d[i + lag]);
  }
  var /= n - lag;
  cov /= n - lag;
  // 200000 rows with a correlation time of 20 rows are ~5000 independent ones: the standard
  // deviation is known to 1 % (1 sigma) and the correlation to 0.02; 5 % and 0.06 are 5 and 3
  // sigma.
  EXPECT_NEAR(std::sqrt(var.x()), 0.01, 5e-4);
  EXPECT_NEAR(std::sqrt(var.y()), 0.01, 5e-4);
  EXPECT_NEAR(std::sqrt(var.z()), 0.02, 1e-3);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(cov[k] / var[k], std::exp(-1.0), 0.06) << k;
}

// Episodes start at their rate per minute spent fixed and last an exponential time: the share of
// rows in them is rate * mean / (1 + rate * mean); a single-point episode is followed by float;
// a dropout writes no row; latency delays the row's time, not its position.
TEST(Rtk, EpisodesDropoutsAndLatencyHaveTheirRatesAndLengths) {
  RtkParams params = whiteNoiseOnly();
  params.sigma_horizontal_m = params.sigma_vertical_m = 0.0;
  params.float_episodes = {2.0, 6.0, 0.3, 0.5};   // share 0.2 / 1.2
  params.single_episodes = {0.5, 4.0, 1.5, 2.5};  // then float
  params.dropouts = {1.0, 3.0, 0.0, 0.0};         // share 0.05 / 1.05
  params.latency_s = 0.15;
  RtkSimulator rtk(params, 11);
  const TrajectoryPoint truth = movingTruth(0.0);
  const Vec3 p_true = truth.p_w_b + truth.q_w_b * params.p_b_antenna_m;
  const int64_t period_ns = 100000000;
  const int n = 2000000;  // 200000 s: some 8000 float and 1600 single-point episodes
  int dropped = 0, fixed = 0, single = 0, floating = 0, single_to_float = 0, single_to_fixed = 0;
  int previous_fix = 4;
  for (int i = 0; i < n; ++i) {
    const std::optional<RtkSample> s = rtk.measure(i * period_ns, truth);
    if (!s) {
      ++dropped;
      continue;
    }
    EXPECT_EQ(s->t_ns, i * period_ns + 150000000);
    const Vec3 error = enuOf(params, *s) - p_true;
    if (s->fix == 4) {
      ++fixed;
      EXPECT_LT(error.norm(), 1e-3);
      EXPECT_LT(s->std_enu_m.norm(), 1e-12);
    } else if (s->fix == 5) {
      ++floating;
      EXPECT_NEAR(s->std_enu_m.z(), 0.5, 1e-12);
    } else {
      ASSERT_EQ(s->fix, 1);
      ++single;
      EXPECT_NEAR(s->std_enu_m.x(), 1.5, 1e-12);
    }
    if (previous_fix == 1 && s->fix != 1) ++(s->fix == 5 ? single_to_float : single_to_fixed);
    previous_fix = s->fix;
  }
  // Dropouts run on their own: 1/min of 3 s, a share of 0.05 / 1.05 of the time.
  EXPECT_NEAR(static_cast<double>(dropped) / n, 0.05 / 1.05, 0.004);
  // Per minute fixed: 2 float episodes of 6 s and 0.5 single ones of 4 s + 6 s float.
  const double per_fixed_minute = 60.0 + 2.0 * 6.0 + 0.5 * (4.0 + 6.0);
  const int written = n - dropped;
  EXPECT_NEAR(static_cast<double>(fixed) / written, 60.0 / per_fixed_minute, 0.01);
  EXPECT_NEAR(static_cast<double>(single) / written, 2.0 / per_fixed_minute, 0.005);
  EXPECT_NEAR(static_cast<double>(floating) / written, 15.0 / per_fixed_minute, 0.01);
  EXPECT_GT(single_to_float, 1000);
  EXPECT_LT(single_to_fixed, single_to_float / 20);  // only across a dropout
}

TEST(Rtk, WithoutNoiseTheReceiverIsIdeal) {
  RtkParams params;  // every quirk at its default
  params.noise = false;
  RtkSimulator rtk(params, 2);
  const TrajectoryPoint truth = movingTruth(1.0);
  const Vec3 p_true = truth.p_w_b + truth.q_w_b * params.p_b_antenna_m;
  for (int i = 0; i < 100000; ++i) {
    const std::optional<RtkSample> s = rtk.measure(i * 100000000ll, truth);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->fix, 4);
    EXPECT_EQ(s->t_ns, i * 100000000ll);
    EXPECT_LT((enuOf(params, *s) - p_true).norm(), 1e-3);
  }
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
