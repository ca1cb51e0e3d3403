// A synthetic take-off for evaluator tests: analytic ground truth in the simulator's ENU world,
// RTK fixes of the antenna (exact, 10 Hz), ground truth at 200 Hz, and an estimate at 20 Hz in
// a yawed, shifted world with a known drift that starts after the init window.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

#include <GeographicLib/LocalCartesian.hpp>

#include "core/lie.h"
#include "core/measurements.h"
#include "core/time.h"
#include "io/asl_files.h"
#include "io/json.h"
#include "io/sensor_yaml.h"

namespace hvio::eval::test {

constexpr int64_t kT0Ns = 1'000'000'000'012'345;  // datasets never start at 0
constexpr double kDurationS = 30.0;
constexpr double kWindowStartS = 5.0;
constexpr double kWindowEndS = 7.0;
const Vec3 kLeverArm(0.1, 0.05, 0.2);

inline Vec3 truthPosition(double t) {
  return Vec3(0.5 * t + 2.0 * std::sin(0.3 * t), 1.5 * (1.0 - std::cos(0.2 * t)),
              5.0 * (1.0 - std::exp(-t / 3.0)));
}

inline Vec3 truthVelocity(double t) {
  return Vec3(0.5 + 0.6 * std::cos(0.3 * t), 0.3 * std::sin(0.2 * t),
              5.0 / 3.0 * std::exp(-t / 3.0));
}

inline Quat truthAttitude(double t) {
  return Quat(Eigen::AngleAxisd(0.3 + 0.05 * t, Vec3::UnitZ()) *
              Eigen::AngleAxisd(0.03 * std::cos(0.4 * t), Vec3::UnitY()) *
              Eigen::AngleAxisd(0.05 * std::sin(0.5 * t), Vec3::UnitX()));
}

// The estimate's drift in ENU: zero up to the end of the init window, then linear.
inline Vec3 drift(double t) {
  const double dt = std::max(0.0, t - kWindowEndS);
  return Vec3(0.02 * dt, 0.0, -0.01 * dt);
}
inline Vec3 driftRate(double t) { return t > kWindowEndS ? Vec3(0.02, 0.0, -0.01) : Vec3::Zero(); }

// The estimator's world: yawed by 1 rad and shifted against ENU.
inline SE3 worldFromEnu() {
  return SE3(Quat(Eigen::AngleAxisd(1.0, Vec3::UnitZ())), Vec3(3.0, -2.0, 0.5));
}

inline std::vector<NavState> truthStates(double rate_hz) {
  std::vector<NavState> states;
  const int n = static_cast<int>(kDurationS * rate_hz);
  for (int i = 0; i <= n; ++i) {
    const double t = i / rate_hz;
    NavState s;
    s.t_ns = kT0Ns + secondsToNs(t);
    s.p_w_b = truthPosition(t);
    s.q_w_b = truthAttitude(t);
    s.v_w_b = truthVelocity(t);
    states.push_back(s);
  }
  return states;
}

// Estimate rows at 20 Hz from 0.5 s to 29.5 s.
inline std::vector<NavState> estimateStates() {
  const SE3 T_w_e = worldFromEnu();
  std::vector<NavState> states;
  for (int i = 10; i <= 590; ++i) {
    const double t = i / 20.0;
    NavState s;
    s.t_ns = kT0Ns + secondsToNs(t);
    s.p_w_b = T_w_e * (truthPosition(t) + drift(t));
    s.q_w_b = T_w_e.quat() * truthAttitude(t);
    s.v_w_b = T_w_e.quat() * (truthVelocity(t) + driftRate(t));
    states.push_back(s);
  }
  return states;
}

struct FixtureOptions {
  bool rtk = true;
  bool groundtruth = true;
  bool run_json = true;
  double float_from_s = -1.0;  // RTK rows in [float_from_s, float_to_s] get fix 5
  double float_to_s = -1.0;
  double rtk_latency_s = 0.0;          // RTK rows written this long after their position's time
  bool latency_in_sensor_yaml = true;  // rtk0/sensor.yaml latency_s says so
};

// Writes DIR/dataset (ASL) and DIR/run (trajectory.csv, run.json, features.csv).
inline void writeFixture(const std::string& dir, const FixtureOptions& options = {}) {
  namespace fs = std::filesystem;
  fs::remove_all(dir);
  const std::string mav0 = dir + "/dataset/mav0";
  fs::create_directories(mav0 + "/rtk0");
  fs::create_directories(dir + "/run");
  if (options.rtk) {
    // The simulator's RTK origin; the evaluator's origin is the first fix, elsewhere.
    const GeographicLib::LocalCartesian origin(47.3977, 8.5456, 410.0);
    std::vector<RtkSample> rtk;
    for (const NavState& s : truthStates(10.0)) {
      const Vec3 p_a = s.p_w_b + s.q_w_b * kLeverArm;
      RtkSample r;
      r.t_ns = s.t_ns + secondsToNs(options.rtk_latency_s);
      origin.Reverse(p_a.x(), p_a.y(), p_a.z(), r.latitude_deg, r.longitude_deg, r.altitude_m);
      const double t = nsToSeconds(s.t_ns - kT0Ns);
      if (t >= options.float_from_s && t <= options.float_to_s) r.fix = 5;
      rtk.push_back(r);
    }
    writeRtkCsv(mav0 + "/rtk0/data.csv", rtk);
    RtkCalibration calib;
    calib.p_b_antenna = kLeverArm;
    if (options.latency_in_sensor_yaml) calib.latency_s = options.rtk_latency_s;
    writeRtkSensorYaml(mav0 + "/rtk0/sensor.yaml", calib, "test antenna");
  }
  if (options.groundtruth) {
    fs::create_directories(mav0 + "/state_groundtruth_estimate0");
    writeStateCsv(mav0 + "/state_groundtruth_estimate0/data.csv", truthStates(200.0));
  }
  writeStateCsv(dir + "/run/trajectory.csv", estimateStates());
  if (options.run_json) {
    Json run = Json::object();
    run["version"] = "test";
    Json& init = run["init"];
    init["method"] = "homography";
    init["success"] = true;
    init["t_ns"] = kT0Ns + secondsToNs(kWindowEndS);
    init["window_t_start_ns"] = kT0Ns + secondsToNs(kWindowStartS);
    init["window_t_end_ns"] = kT0Ns + secondsToNs(kWindowEndS);
    Json indicator = Json::array();
    for (int i = 0; i < 40; ++i) indicator.push(0.001 * (i % 7));
    init["homography_indicator"] = indicator;
    run["real_time_factor"] = 1.5;
    std::ofstream(dir + "/run/run.json") << run.dump() << '\n';
    // features.csv as a run writes it: the back end's columns empty before its first solve.
    std::ofstream features(dir + "/run/features.csv");
    features << "#timestamp [ns],tracks,new,stereo_matches,coverage,parallax_px,keyframe,"
                "rejected_flow,rejected_ransac,rejected_stereo,sigma_px,sigma_stereo_px,"
                "sigma_stereo_p90_px,sigma_temporal_px,sigma_temporal_p90_px,whitened_median,"
                "whitened_p90,outliers_removed,features_removed\n";
    for (int k = 0; k < 20; ++k) {
      features << kT0Ns + k * 50'000'000 << ",100,10,60,1,2.5,0,0,0,0";
      if (k < 5) {
        features << ",,,,,,,,,\n";
      } else {
        features << ",1.2,0.5,0.8,1.3," << 2.0 + 0.1 * k << ",0.5,1.4,2,0\n";
      }
    }
  }
}

}  // namespace hvio::eval::test
