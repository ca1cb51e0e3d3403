// A synthetic take-off for the initializer tests: a downward stereo rig (the simulator's
// calibration, with its mounting tilt and lever arm) climbing and turning over random points on
// the ground plane z = 0, observed at keyframes through the exact projection, with analytic
// IMU samples at 200 Hz, the normalized feature velocities the front end measures (the backward
// difference of the exact projections over the frame interval before each keyframe, independent
// of the motion-field model under test) and IMU-only states that are the truth perturbed
// (except frame 0, whose pose the initializers keep).
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <vector>

#include "core/lie.h"
#include "init/window_frame.h"
#include "sim/simulate.h"

namespace hvio::init::test {

struct SyntheticOptions {
  int frames = 10;
  double keyframe_dt_s = 0.2;
  double noise_px = 0.0;  // Gaussian noise on every observed coordinate (both cameras)
  double velocity_noise_px_per_s = 0.0;
  double feature_interval_s = 0.05;     // the camera's frame interval, 20 Hz
  Vec3 gyro_bias_radps = Vec3::Zero();  // true bias in the gyro samples; the states say 0
  // IMU-only error of frames 1.. (frame 0 is exact): position, attitude, velocity.
  double state_position_error_m = 0.1;
  double state_attitude_error_rad = 0.01;
  double state_velocity_error_mps = 0.2;
  uint64_t seed = 7;
};

struct SyntheticWindow {
  Calibration calib;
  std::vector<NavState> truth;  // per window frame
  std::vector<Vec3> w_b_true;   // true body rates per window frame
  std::vector<WindowFrame> window;
};

// Climb from 1.2 m with forward and sideways drift, accelerating, while yawing and rocking.
inline NavState syntheticState(double t) {
  const Vec3 p0(0.1, -0.2, 1.2);
  const Vec3 v0(0.4, 0.2, 1.0);
  const Vec3 a(0.2, -0.1, 0.5);
  NavState s;
  s.p_w_b = p0 + v0 * t + 0.5 * a * t * t;
  s.v_w_b = v0 + a * t;
  const double yaw = 0.2 + 0.3 * t;
  const double pitch = 0.04 * std::cos(1.5 * t);
  const double roll = 0.05 * std::sin(2.0 * t);
  s.q_w_b = Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                 Eigen::AngleAxisd(roll, Vec3::UnitX()));
  return s;
}

inline Vec3 syntheticAcceleration() { return Vec3(0.2, -0.1, 0.5); }

// Body rate by a central difference of the attitude (error ~h^2, far below the tolerances).
inline Vec3 syntheticRate(double t) {
  const double h = 1e-5;
  return logQuat(syntheticState(t - h).q_w_b.conjugate() * syntheticState(t + h).q_w_b) / (2.0 * h);
}

inline std::optional<Vec2> projectNormalized(const SE3& T_c_w, const Vec3& p_w) {
  const Vec3 p_c = T_c_w * p_w;
  if (p_c.z() <= 0.05) return std::nullopt;
  return Vec2(p_c.x() / p_c.z(), p_c.y() / p_c.z());
}

inline SyntheticWindow makeSyntheticWindow(const SyntheticOptions& o) {
  SyntheticWindow out;
  out.calib = sim::makeCalibration(sim::SimParams());
  const Calibration& c = out.calib;
  const CameraModel& cam = c.cam0.model;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double noise_xy = o.noise_px / cam.fu();
  const double t0_s = 100.0;
  auto T_c_w_at = [&](double t, const CameraCalibration& cc) {
    const NavState s = syntheticState(t);
    return (SE3(s.q_w_b, s.p_w_b) * cc.T_b_c).inverse();
  };
  auto inImage = [&](const SE3& T_c_w, const Vec3& p_w) {
    Vec2 uv;
    return cam.project(T_c_w * p_w, &uv) && cam.isInImage(uv, 2.0);
  };
  // Ground points: 25 new ones inside the footprint of every keyframe's left camera (about 150
  // per frame, the front end's budget).
  std::vector<Vec3> points_w;
  for (int k = 0; k < o.frames; ++k) {
    const SE3 T_w_c = T_c_w_at(k * o.keyframe_dt_s, c.cam0).inverse();
    for (int n = 0; n < 25; ++n) {
      const Vec2 uv(uniform(rng) * cam.width(), uniform(rng) * cam.height());
      const Vec3 d = T_w_c.rotation() * cam.unproject(uv);
      points_w.push_back(T_w_c.translation() - T_w_c.translation().z() / d.z() * d);
    }
  }
  const double imu_dt_s = 1.0 / c.imu.rate_hz;
  auto imuSample = [&](double t) {
    const NavState s = syntheticState(t);
    ImuSample m;
    m.t_ns = static_cast<int64_t>(std::llround((t0_s + t) * 1e9));
    m.w_b_radps = syntheticRate(t) + o.gyro_bias_radps;
    m.a_b_mps2 = s.q_w_b.conjugate() * (syntheticAcceleration() - Vec3(0, 0, -9.81));
    return m;
  };
  std::map<size_t, int> age;
  for (int k = 0; k < o.frames; ++k) {
    const double t = k * o.keyframe_dt_s;
    WindowFrame f;
    f.t_ns = static_cast<int64_t>(std::llround((t0_s + t) * 1e9));
    f.features.t_ns = f.t_ns;
    const SE3 T_c0_w = T_c_w_at(t, c.cam0);
    const SE3 T_c1_w = T_c_w_at(t, c.cam1);
    for (size_t id = 0; id < points_w.size(); ++id) {
      if (!inImage(T_c0_w, points_w[id])) continue;
      frontend::FeatureObservation obs;
      obs.id = static_cast<int64_t>(id);
      // Tracked since before the window: every observation has a measured velocity.
      obs.age = ++age[id] + 1;
      obs.xy = *projectNormalized(T_c0_w, points_w[id]) + noise_xy * Vec2(normal(rng), normal(rng));
      obs.uv_px = cam.normalizedToPixel(obs.xy);
      const auto before =
          projectNormalized(T_c_w_at(t - o.feature_interval_s, c.cam0), points_w[id]);
      obs.velocity_xy_per_s =
          (*projectNormalized(T_c0_w, points_w[id]) - *before) / o.feature_interval_s +
          o.velocity_noise_px_per_s / cam.fu() * Vec2(normal(rng), normal(rng));
      if (inImage(T_c1_w, points_w[id])) {
        frontend::RightObservation right;
        right.xy =
            *projectNormalized(T_c1_w, points_w[id]) + noise_xy * Vec2(normal(rng), normal(rng));
        right.uv_px = c.cam1.model.normalizedToPixel(right.xy);
        obs.right = right;
      }
      f.features.features.push_back(obs);
    }
    const NavState truth = syntheticState(t);
    NavState& state = f.state;
    state = truth;
    state.t_ns = f.t_ns;
    out.truth.push_back(state);
    if (k > 0) {
      const Vec3 dp(normal(rng), normal(rng), normal(rng));
      const Vec3 dtheta(normal(rng), normal(rng), normal(rng));
      const Vec3 dv(normal(rng), normal(rng), normal(rng));
      state.p_w_b += o.state_position_error_m * dp.normalized();
      state.q_w_b = state.q_w_b * expQuat(o.state_attitude_error_rad * dtheta.normalized());
      state.v_w_b += o.state_velocity_error_mps * dv.normalized();
    }
    out.w_b_true.push_back(syntheticRate(t));
    auto integrate = [&](double t_start, double dt_s) {
      const int steps = std::max(1, static_cast<int>(std::lround(dt_s / imu_dt_s)));
      auto p = std::make_shared<imu::Preintegration>(imuSample(t_start), imu::ImuBias(), c.imu);
      for (int n = 1; n <= steps; ++n) p->add(imuSample(t_start + n * dt_s / steps));
      return p;
    };
    f.imu_over_feature_interval = integrate(t - o.feature_interval_s, o.feature_interval_s);
    if (k > 0) f.imu_from_previous = integrate((k - 1) * o.keyframe_dt_s, o.keyframe_dt_s);
    out.window.push_back(f);
  }
  return out;
}

}  // namespace hvio::init::test
