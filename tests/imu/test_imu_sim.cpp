// IMU module measured on the simulator's IMU (vertical take-off: 3 s at rest, climb with rotor
// vibration, consumer MEMS noise and turn-on biases): pre-integrated deltas vs the truth, and
// the IMU-only dead-reckoning drift over 5 s after a static alignment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "core/lie.h"
#include "core/time.h"
#include "imu/preintegration.h"
#include "imu/propagation.h"
#include "imu/static_alignment.h"
#include "sim/simulate.h"
#include "sim_dataset.h"

namespace hvio::imu {
namespace {

struct SimImu {
  std::vector<ImuSample> samples;
  std::vector<sim::TrajectoryPoint> truth;  // at each sample
  std::vector<ImuBias> bias;                // true bias at each sample
  ImuCalibration noise;
  double lift_off_s = 0.0;
  double gravity_mps2 = 0.0;  // the simulated world's
};

SimImu simulateImu(bool noise, double duration_s) {
  sim::SimParams params = sim::loadScenario("configs/sim/vertical_takeoff.yaml", {"seed=3"});
  params.imu.noise = noise;
  const std::unique_ptr<sim::Scene> scene = sim::makeScene(params);
  const sim::Trajectory trajectory = sim::makeTrajectory(params, *scene);
  sim::ImuSimulator imu(params.imu, trajectory.gravityMps2(), params.seed);
  SimImu out;
  out.noise = sim::makeCalibration(params).imu;
  out.lift_off_s = trajectory.liftOffTime();
  out.gravity_mps2 = trajectory.gravityMps2();
  const int64_t t0_ns = secondsToNs(params.start_time_s);
  const int64_t period_ns = std::llround(1e9 / params.imu.rate_hz);
  for (int64_t k = 0; k * period_ns <= secondsToNs(duration_s); ++k) {
    const sim::TrajectoryPoint p = trajectory.evaluate(nsToSeconds(k * period_ns));
    out.truth.push_back(p);
    out.bias.push_back({imu.gyroBias(), imu.accelBias()});
    out.samples.push_back(imu.measure(t0_ns + k * period_ns, p));
  }
  return out;
}

struct DeltaErrors {
  std::vector<double> rotation_rad;
  std::vector<double> velocity_mps;
  std::vector<double> position_m;
  std::vector<double> nees;  // e^T P^-1 e of [p, theta, v]
};

// Pre-integrations of interval_s from first_s on, at the true bias of their first sample.
DeltaErrors deltaErrors(const SimImu& d, double first_s, double interval_s, int count) {
  const Vec3 g_w(0, 0, -d.gravity_mps2);
  const size_t step = static_cast<size_t>(std::lround(interval_s * d.noise.rate_hz));
  DeltaErrors out;
  for (int n = 0; n < count; ++n) {
    const size_t i = static_cast<size_t>(std::lround(first_s * d.noise.rate_hz)) + n * step;
    const size_t j = i + step;
    Preintegration p(d.samples[i], d.bias[i], d.noise);
    for (size_t k = i + 1; k <= j; ++k) p.add(d.samples[k]);
    const sim::TrajectoryPoint& a = d.truth[i];
    const sim::TrajectoryPoint& b = d.truth[j];
    const double T = p.dtSeconds();
    const Mat3 R_i_w = a.q_w_b.toRotationMatrix().transpose();
    Vec9 e;
    e.segment<3>(0) = p.deltaP() - R_i_w * (b.p_w_b - a.p_w_b - a.v_w_b * T - 0.5 * g_w * T * T);
    e.segment<3>(3) = logQuat((a.q_w_b.conjugate() * b.q_w_b).conjugate() * p.deltaQ());
    e.segment<3>(6) = p.deltaV() - R_i_w * (b.v_w_b - a.v_w_b - g_w * T);
    out.position_m.push_back(e.segment<3>(0).norm());
    out.rotation_rad.push_back(e.segment<3>(3).norm());
    out.velocity_mps.push_back(e.segment<3>(6).norm());
    out.nees.push_back(e.dot(p.covariance().topLeftCorner<9, 9>().inverse() * e));
  }
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double maxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

TEST(ImuOnSimulation, PreintegratedDeltasMatchTheTruth) {
  // 0.5 s intervals (a keyframe spacing of the paper's 20 Hz camera at 10 frames) over the climb.
  const SimImu ideal = simulateImu(false, 9.0);
  const DeltaErrors clean = deltaErrors(ideal, 3.0, 0.5, 12);
  std::printf(
      "noise-free sim IMU, 12 x 0.5 s in flight: max error rot %.2e rad, vel %.2e m/s, "
      "pos %.2e m\n",
      maxOf(clean.rotation_rad), maxOf(clean.velocity_mps), maxOf(clean.position_m));
  // Without noise only the discretization remains. The 38-61 Hz rotor vibration (up to
  // 1.5 m/s^2, 0.05 rad/s) sampled at 200 Hz is what the mid-point rule integrates worst: its
  // error per 5 ms step is ~ a_vib (w dt)^2 dt / 12 ~ 1.5 * 2.3 * 0.005 / 12 ~ 1.4e-3 m/s of
  // oscillating error, which largely cancels over an interval. Bounds: 5e-3 m/s, 1e-3 m, 1e-3 rad.
  EXPECT_LT(maxOf(clean.velocity_mps), 5e-3);
  EXPECT_LT(maxOf(clean.position_m), 1e-3);
  EXPECT_LT(maxOf(clean.rotation_rad), 1e-3);

  const SimImu noisy = simulateImu(true, 9.0);
  const DeltaErrors e = deltaErrors(noisy, 3.0, 0.5, 12);
  std::printf(
      "noisy sim IMU, 12 x 0.5 s in flight: median error rot %.2e rad, vel %.2e m/s, "
      "pos %.2e m; median NEES %.2f (9 dof, expect ~8.3)\n",
      median(e.rotation_rad), median(e.velocity_mps), median(e.position_m), median(e.nees));
  // With noise, the covariance must describe the errors: the normalized error of a consistent
  // 9-dof estimate is chi-square(9), median 8.3, 99.9 % below 27.9. The median of 12 stays within
  // [3, 20] unless the covariance is off by a factor ~2.5 either way.
  EXPECT_GT(median(e.nees), 3.0);
  EXPECT_LT(median(e.nees), 20.0);
}

TEST(ImuOnSimulation, DeadReckoningDriftOverFiveSeconds) {
  const SimImu d = simulateImu(true, 10.0);
  StaticAligner aligner{ImuParams()};
  size_t k = 0;
  while (!aligner.add(d.samples[k])) ++k;
  const StaticAlignment a = aligner.align();
  ASSERT_TRUE(a.at_rest);
  ImuPropagator prop(a.state, d.samples.front(), Vec3(0, 0, -9.81));
  // The truth in the aligned world: origin at the start, rotated by the yaw of the alignment
  // only (so that the alignment's tilt error shows as drift).
  const Mat3 M =
      a.state.q_w_b.toRotationMatrix() * d.truth.front().q_w_b.toRotationMatrix().transpose();
  const Mat3 R_yaw =
      Eigen::AngleAxisd(std::atan2(M(1, 0), M(0, 0)), Vec3::UnitZ()).toRotationMatrix();
  const size_t end = static_cast<size_t>(std::lround((d.lift_off_s + 5.0) * d.noise.rate_hz));
  for (size_t n = 1; n <= end; ++n) prop.propagate(d.samples[n]);
  const Vec3 truth = R_yaw * (d.truth[end].p_w_b - d.truth.front().p_w_b);
  const Vec3 error = prop.state().p_w_b - truth;
  const double climb = (d.truth[end].p_w_b - d.truth.front().p_w_b).norm();
  std::printf(
      "sim IMU-only drift 5 s after lift-off (%.1f s after start, %.1f m climbed): "
      "%.3f m (x %.3f, y %.3f, z %.3f)\n",
      nsToSeconds(d.samples[end].t_ns - d.samples.front().t_ns), climb, error.norm(), error.x(),
      error.y(), error.z());
  // Budget over the 8 s since the start: the horizontal turn-on accelerometer bias (0.1 m/s^2)
  // is absorbed as tilt at rest and only reappears as the attitude changes (5 degrees of yaw:
  // 0.1 * 0.09 = 0.009 m/s^2 -> 0.1 m over 5 s); gyro-bias error after alignment
  // (2.6e-4 / sqrt(1 s) rad/s -> g b T^3 / 6 = 0.2 m over 8 s); noise and bias random walks as in
  // the analytic test scaled to 8 s and this IMU (~0.25 m). Bound: 1 m.
  EXPECT_LT(error.norm(), 1.0);
}

}  // namespace
}  // namespace hvio::imu
