// A simulated flight run through the front end, and the sliding window seeded from the ground
// truth and run over the rest of it: shared by the end-to-end test and bench_backend.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "backend/sliding_window.h"
#include "core/statistics.h"
#include "core/time.h"
#include "frontend/feature_tracker.h"
#include "imu/imu_buffer.h"
#include "io/asl_files.h"
#include "io/asl_reader.h"
#include "sim/simulate.h"
#include "sim_dataset.h"

namespace hvio::test {

struct SimFlight {
  Calibration calibration;
  Vec3 g_w = Vec3::Zero();
  imu::ImuBuffer imu;
  std::vector<frontend::FrameFeatures> frames;  // every stereo frame, front-end output
  std::map<int64_t, NavState> truth;            // at every IMU / camera time
};

// Simulates `scenario` (with overrides) into dir and runs the front end over it.
inline SimFlight simulateFlight(const std::string& scenario,
                                const std::vector<std::string>& overrides, const std::string& dir) {
  const sim::SimParams params = simulateDataset(scenario, overrides, dir);
  SimFlight f;
  f.g_w = Vec3(0, 0, -sim::originGravityMps2(params.rtk));
  AslDataset dataset(dir);
  f.calibration = dataset.calibration();
  for (const NavState& s : readStateCsv(dataset.layout().groundTruth() + "/data.csv").states) {
    f.truth[s.t_ns] = s;
  }
  frontend::FeatureTracker tracker(frontend::FrontendParams(), f.calibration);
  while (auto m = dataset.next()) {
    if (const auto* imu = std::get_if<ImuSample>(&*m)) f.imu.add(*imu);
    if (const auto* frame = std::get_if<StereoFrame>(&*m))
      f.frames.push_back(tracker.process(*frame));
  }
  return f;
}

// The truth in a world with the truth's start pose: origin at the start position, x along the
// start heading (gravity stays along -z).
inline SE3 startWorld(const SimFlight& f) {
  const NavState& s0 = f.truth.begin()->second;
  const Vec3 x = s0.q_w_b * Vec3::UnitX();
  const SE3 T_w_start(Quat(Eigen::AngleAxisd(std::atan2(x.y(), x.x()), Vec3::UnitZ())), s0.p_w_b);
  return T_w_start.inverse();
}

inline NavState inWorld(const SE3& T_start_w, NavState s) {
  s.p_w_b = T_start_w * s.p_w_b;
  s.q_w_b = T_start_w.quat() * s.q_w_b;
  s.v_w_b = T_start_w.quat() * s.v_w_b;
  return s;
}

// Index of the first frame seeding the window: the first keyframe after a climb of climb_m.
inline size_t seedStart(const SimFlight& f, double climb_m) {
  const double z0 = f.truth.begin()->second.p_w_b.z();
  for (size_t k = 0; k < f.frames.size(); ++k) {
    if (f.truth.at(f.frames[k].t_ns).p_w_b.z() - z0 > climb_m && f.frames[k].stats.keyframe) {
      return k;
    }
  }
  return f.frames.size();
}

// The window_size keyframes from frames[first] on, with true states (biases included) and the
// IMU pre-integrated between them at the true bias. Returns the index after the last one.
inline size_t seedWindow(const SimFlight& f, size_t first, int window_size,
                         std::vector<init::WindowFrame>* window) {
  const SE3 T_start_w = startWorld(f);
  size_t k = first;
  for (; k < f.frames.size() && static_cast<int>(window->size()) < window_size; ++k) {
    if (!f.frames[k].stats.keyframe) continue;
    init::WindowFrame w;
    w.t_ns = f.frames[k].t_ns;
    w.features = f.frames[k];
    w.state = inWorld(T_start_w, f.truth.at(w.t_ns));
    if (!window->empty()) {
      const NavState& prev = window->back().state;
      w.imu_from_previous = std::make_shared<imu::Preintegration>(
          f.imu.integrate(window->back().t_ns, w.t_ns, {prev.bias_gyro_radps, prev.bias_accel_mps2},
                          f.calibration.imu));
    }
    window->push_back(std::move(w));
  }
  return k;
}

struct VioErrors {
  int frames = 0;
  double rmse_m = 0.0;  // over every frame after the seed window
  double max_m = 0.0;
  double final_m = 0.0;
  double imu_only_final_m = 0.0;          // dead reckoning from the last seed keyframe, same span
  double path_m = 0.0;                    // true path length over the span
  double median_sigma_px = 0.0;           // median over the solves of their median sigma
  double median_stereo_sigma_px = 0.0;    // the same of type 1 only
  double median_temporal_sigma_px = 0.0;  // and of type 2 only
  double span_s = 0.0;
};

inline VioErrors runVio(const SimFlight& f, const backend::BackendParams& params,
                        const backend::PixelDeviationParams& pixel_deviation, double climb_m) {
  std::vector<init::WindowFrame> window;
  const size_t next = seedWindow(f, seedStart(f, climb_m), params.window_size, &window);
  VioErrors e;
  if (static_cast<int>(window.size()) < params.window_size) return e;
  const NavState seed = window.back().state;
  backend::SlidingWindow vio(params, pixel_deviation, f.calibration, f.g_w);
  vio.initialize(std::move(window));
  const SE3 T_start_w = startWorld(f);
  double sum_sq = 0.0;
  std::vector<double> sigmas;
  std::vector<double> stereo_sigmas;
  std::vector<double> temporal_sigmas;
  Vec3 last_truth = inWorld(T_start_w, f.truth.at(seed.t_ns)).p_w_b;
  for (size_t k = next; k < f.frames.size(); ++k) {
    const NavState est = vio.addFrame(f.frames[k].t_ns, f.frames[k], f.imu);
    const Vec3 truth = inWorld(T_start_w, f.truth.at(est.t_ns)).p_w_b;
    const double err = (est.p_w_b - truth).norm();
    sum_sq += err * err;
    e.max_m = std::max(e.max_m, err);
    e.final_m = err;
    e.path_m += (truth - last_truth).norm();
    last_truth = truth;
    if (vio.lastSolve().median_sigma_px) sigmas.push_back(*vio.lastSolve().median_sigma_px);
    stereo_sigmas.push_back(vio.lastSolve().median_stereo_sigma_px);
    temporal_sigmas.push_back(vio.lastSolve().median_temporal_sigma_px);
    ++e.frames;
  }
  if (e.frames == 0) return e;
  e.rmse_m = std::sqrt(sum_sq / e.frames);
  e.median_sigma_px = median(sigmas);
  e.median_stereo_sigma_px = median(stereo_sigmas);
  e.median_temporal_sigma_px = median(temporal_sigmas);
  // IMU-only: one pre-integration from the seed to the last frame at the seed's (true) bias.
  const int64_t t_end = f.frames.back().t_ns;
  const imu::Preintegration p = f.imu.integrate(
      seed.t_ns, t_end, {seed.bias_gyro_radps, seed.bias_accel_mps2}, f.calibration.imu);
  const Vec3 p_imu = imu::predictState(seed, p, f.g_w).p_w_b;
  e.imu_only_final_m = (p_imu - inWorld(T_start_w, f.truth.at(t_end)).p_w_b).norm();
  e.span_s = p.dtSeconds();
  return e;
}

inline void printErrors(const char* name, const VioErrors& e) {
  std::printf(
      "%s: %d frames over %.1f s (%.1f m path): RMSE %.3f m, max %.3f m, final %.3f m (%.2f %% "
      "of path); IMU-only final %.3f m; median sigma %.2f px (stereo %.2f, temporal %.2f)\n",
      name, e.frames, e.span_s, e.path_m, e.rmse_m, e.max_m, e.final_m,
      100.0 * e.final_m / std::max(e.path_m, 1e-9), e.imu_only_final_m, e.median_sigma_px,
      e.median_stereo_sigma_px, e.median_temporal_sigma_px);
}

}  // namespace hvio::test
