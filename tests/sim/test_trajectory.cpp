#include <cmath>

#include <gtest/gtest.h>

#include "core/lie.h"
#include "core/time.h"
#include "io/asl_files.h"
#include "sim/simulate.h"
#include "sim/trajectory.h"
#include "sim_fixture.h"
#include "test_utils.h"

namespace hvio::sim {
namespace {

// Any gravity: the trajectory takes the world's as a parameter (not the estimator's 9.81).
constexpr double kTestGravityMps2 = 9.79;

// A flight with climbs, turns, yaw changes and a descent, so every axis and rate is exercised.
std::vector<Waypoint> manoeuvres() {
  return {{0.0, Vec3(0, 0, 0.2), 0.0},     {2.0, Vec3(0, 0, 0.2), 0.0},
          {4.0, Vec3(1.0, 0.5, 2.0), 0.3}, {6.0, Vec3(4.0, 2.0, 4.0), 1.2},
          {8.0, Vec3(5.0, 6.0, 3.0), 2.0}, {10.0, Vec3(2.0, 8.0, 3.5), 1.0},
          {12.0, Vec3(2.0, 8.0, 3.5), 1.0}};
}

TEST(Trajectory, AnalyticDerivativesMatchFiniteDifferences) {
  const Trajectory trajectory(manoeuvres(), VibrationParams{}, kTestGravityMps2, 7);
  const double h = 1e-5;
  for (double t = 0.3; t < 12.0; t += 0.37) {
    const TrajectoryPoint p = trajectory.evaluate(t);
    const TrajectoryPoint a = trajectory.evaluate(t - h), b = trajectory.evaluate(t + h);
    // Central differences are exact to O(h^2 * third derivative); vibration at 61 Hz has
    // derivatives ~(2 pi 61)^3 * 1e-5 m, so these bounds leave a wide margin over the error.
    EXPECT_LT((p.v_w_b - (b.p_w_b - a.p_w_b) / (2 * h)).norm(), 1e-4) << t;
    EXPECT_LT((p.a_w_b - (b.v_w_b - a.v_w_b) / (2 * h)).norm(), 1e-3) << t;
    const Vec3 w_fd = logQuat(a.q_w_b.conjugate() * b.q_w_b) / (2 * h);
    EXPECT_LT((p.w_b_radps - w_fd).norm(), 1e-4) << t;
  }
}

TEST(Trajectory, RestsExactlyBeforeSpinUpAndHoldsAfterTheEnd) {
  VibrationParams vibration;
  const Trajectory trajectory(manoeuvres(), vibration, kTestGravityMps2, 7);
  EXPECT_DOUBLE_EQ(trajectory.liftOffTime(), 2.0);
  for (double t = 0.0; t < 2.0 - vibration.spinup_s; t += 0.1) {
    const TrajectoryPoint p = trajectory.evaluate(t);
    EXPECT_EQ(p.p_w_b, Vec3(0, 0, 0.2));
    EXPECT_EQ(p.v_w_b, Vec3::Zero());
    EXPECT_EQ(p.w_b_radps, Vec3::Zero());
    EXPECT_NEAR((p.specificForce(kTestGravityMps2) - Vec3(0, 0, kTestGravityMps2)).norm(), 0.0,
                1e-12);
  }
  const TrajectoryPoint end = trajectory.evaluate(20.0);
  EXPECT_LT((end.p_w_b - Vec3(2.0, 8.0, 3.5)).norm(), 1e-3);  // vibration only
}

TEST(Trajectory, NeverDipsBelowAHoldBeforeAClimb) {
  // A fast climb right after a rest: an unlimited Catmull-Rom velocity would make the
  // spline dip below the resting height (into the ground).
  VibrationParams still;
  still.amplitude_m = 0.0;
  still.amplitude_rad = 0.0;
  const Trajectory trajectory({{0.0, Vec3(0, 0, 0.18), 0.0},
                               {3.0, Vec3(0, 0, 0.18), 0.0},
                               {5.0, Vec3(0, 0, 0.8), 0.0},
                               {9.0, Vec3(0, 0, 6.0), 0.0}},
                              still, kTestGravityMps2, 1);
  for (double t = 0.0; t < 9.0; t += 0.01)
    EXPECT_GE(trajectory.evaluate(t).p_w_b.z(), 0.18 - 1e-12);
}

TEST(Trajectory, RejectsBadWaypoints) {
  EXPECT_THROW(Trajectory({{0.0, Vec3(0, 0, 1), 0.0}}, VibrationParams{}, kTestGravityMps2, 1),
               std::invalid_argument);
  EXPECT_THROW(Trajectory({{0.0, Vec3(0, 0, 1), 0.0}, {0.0, Vec3(0, 0, 2), 0.0}}, VibrationParams{},
                          kTestGravityMps2, 1),
               std::invalid_argument);
}

// Integrates IMU samples (biases removed with the ground truth's bias columns) from the true
// initial state with the trapezoidal rule on SO(3) and in velocity, Simpson-like in position,
// in the simulated world's gravity.
std::vector<NavState> integrate(const std::vector<ImuSample>& imu, const std::vector<NavState>& gt,
                                double gravity_mps2) {
  std::vector<NavState> out = {gt.front()};
  const Vec3 g(0, 0, -gravity_mps2);
  for (size_t k = 0; k + 1 < imu.size(); ++k) {
    const double dt = nsToSeconds(imu[k + 1].t_ns - imu[k].t_ns);
    const NavState& s = out.back();
    const Vec3 w0 = imu[k].w_b_radps - gt[k].bias_gyro_radps;
    const Vec3 w1 = imu[k + 1].w_b_radps - gt[k + 1].bias_gyro_radps;
    NavState next;
    next.t_ns = imu[k + 1].t_ns;
    next.q_w_b = (s.q_w_b * expQuat(0.5 * (w0 + w1) * dt)).normalized();
    const Vec3 a0 = s.q_w_b * (imu[k].a_b_mps2 - gt[k].bias_accel_mps2) + g;
    const Vec3 a1 = next.q_w_b * (imu[k + 1].a_b_mps2 - gt[k + 1].bias_accel_mps2) + g;
    next.v_w_b = s.v_w_b + 0.5 * (a0 + a1) * dt;
    next.p_w_b = s.p_w_b + s.v_w_b * dt + (a0 / 3.0 + a1 / 6.0) * dt * dt;
    out.push_back(next);
  }
  return out;
}

struct NoiseFreeData {
  SimParams params;
  std::vector<NavState> gt;
  std::vector<ImuSample> imu;
};

// Writes a long_flight dataset with noise-free IMU (constant non-zero biases) and reads back
// its ground truth and IMU.
NoiseFreeData simulateNoiseFree(const std::vector<std::string>& extra, double duration_s) {
  test::TempDir dir;
  std::vector<std::string> overrides = test::smallSimOverrides();
  overrides.insert(overrides.end(), {"imu.noise=false", "rtk.enabled=false", "camera.rate_hz=5",
                                     "duration_s=" + std::to_string(duration_s)});
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  NoiseFreeData out;
  out.params = sim::loadScenario("configs/sim/long_flight.yaml", overrides);
  simulate(out.params, dir / "ds");
  out.gt = readStateCsv(dir / "ds/mav0/state_groundtruth_estimate0/data.csv").states;
  forEachTimedRow(dir / "ds/mav0/imu0/data.csv",
                  [&](const CsvRow& row, int64_t) { out.imu.push_back(parseImuRow(row)); });
  EXPECT_EQ(out.imu.size(), out.gt.size());
  EXPECT_GT(out.gt.front().bias_accel_mps2.norm(), 0.01);  // biases are present and removed
  return out;
}

// Integrates the noise-free IMU back in the world's gravity: worst position error.
double integrationError(const std::vector<std::string>& extra, double duration_s) {
  const NoiseFreeData data = simulateNoiseFree(extra, duration_s);
  const auto est = integrate(data.imu, data.gt, originGravityMps2(data.params.rtk));
  double worst = 0.0;
  for (size_t k = 0; k < est.size(); ++k)
    worst = std::max(worst, (est[k].p_w_b - data.gt[k].p_w_b).norm());
  return worst;
}

// WGS84 normal gravity from its defining constants, independently of GeographicLib:
// Somigliana's closed formula on the ellipsoid and the second-order height expansion
// (NIMA TR8350.2, eqs. 4-1 and 4-3).
double somiglianaGravityMps2(double latitude_deg, double height_m) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, m = 0.00344978650684;
  const double gamma_e = 9.7803253359, k = 0.00193185265241, e2 = 0.00669437999014;
  const double s2 = std::pow(std::sin(latitude_deg * M_PI / 180.0), 2);
  const double gamma0 = gamma_e * (1.0 + k * s2) / std::sqrt(1.0 - e2 * s2);
  return gamma0 * (1.0 - 2.0 / a * (1.0 + f + m - 2.0 * f * s2) * height_m +
                   3.0 / (a * a) * height_m * height_m);
}

TEST(ImuIntegration, NoiseFreeImuAtRestMeasuresNormalGravityAtTheOrigin) {
  // long_flight rests for its first seconds; the default origin (47.4 deg, 488 m), the
  // equator at sea level and a high-latitude mountain site.
  const std::vector<std::vector<std::string>> origins = {
      {},
      {"rtk.origin_latitude_deg=0", "rtk.origin_altitude_m=0"},
      {"rtk.origin_latitude_deg=78", "rtk.origin_altitude_m=3000"}};
  for (const std::vector<std::string>& origin : origins) {
    const NoiseFreeData data = simulateNoiseFree(origin, 1.0);
    const double expected = somiglianaGravityMps2(data.params.rtk.origin_latitude_deg,
                                                  data.params.rtk.origin_altitude_m);
    // The height expansion is exact to ~1e-9 m/s^2 at 3 km; doubles in the csv to 1e-12.
    EXPECT_NEAR(originGravityMps2(data.params.rtk), expected, 1e-7);
    for (size_t k = 0; k < data.imu.size(); ++k) {
      EXPECT_NEAR((data.imu[k].a_b_mps2 - data.gt[k].bias_accel_mps2).norm(), expected, 1e-7);
    }
  }
  // The default origin's gravity (9.80686) is not the estimator's default 9.81.
  EXPECT_NEAR(originGravityMps2(RtkParams{}), 9.8069, 1e-4);
}

TEST(ImuIntegration, NoiseFreeImuReproducesTheTruthWithoutVibration) {
  // The check: under 1 cm after 10 s (16 s: rest, take-off, climb, forward flight).
  EXPECT_LT(
      integrationError(
          {"trajectory.vibration.amplitude_m=0", "trajectory.vibration.amplitude_rad=0"}, 16.0),
      0.01);
}

TEST(ImuIntegration, NoiseFreeImuReproducesTheTruthWithVibrationAtAHighRate) {
  // Rotor vibration (38-61 Hz) sampled at 200 Hz cannot be integrated to 1 cm by any scheme;
  // sampled at 4 kHz it must be, which checks the analytic vibration derivatives.
  EXPECT_LT(integrationError({"imu.rate_hz=4000"}, 16.0), 0.01);
}

}  // namespace
}  // namespace hvio::sim
