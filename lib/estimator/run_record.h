// Everything a run produces before it is written to RUN_DIR (run_outputs.h).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "backend/sliding_window.h"
#include "core/measurements.h"
#include "frontend/frame_features.h"
#include "imu/static_alignment.h"
#include "init/initializer.h"

namespace hvio::estimator {

// Named phase of the estimator over a time span (run.json "phases").
struct Phase {
  std::string name;  // "imu_only" | "initializing" | "vio"
  int64_t t_start_ns = 0;
  int64_t t_end_ns = 0;
};

struct FrameStatsRow {
  int64_t t_ns = 0;
  frontend::FrameStats stats;
  // The back end's solve of this frame (its pixel deviations, paper eq. 17/20 or the fixed
  // value, and whitened residuals); none before the back end runs.
  std::optional<backend::SolveStats> solve;
  bool still = false;  // the zero-velocity detector found the rig still (estimator.zero_velocity)
};

// run.json "init": the visual-inertial initialization (paper III.B-E).
struct InitRecord {
  std::string method;  // "homography" | "pnp"
  // The start rule: the height climbed before initializing (0: at once; a re-initialization
  // starts at once) and which frames filled the window ("keyframes" | "every_frame").
  double start_height_m = 0.0;
  std::string window_fill;
  bool success = false;
  int attempts = 0;
  std::string last_failure;  // reason of the last failed attempt
  // On success: when, the window (paper IV.A: the init window of the evaluation) and diagnostics.
  std::optional<int64_t> t_ns;
  std::optional<int64_t> window_t_start_ns;
  std::optional<int64_t> window_t_end_ns;
  std::string chosen_solution;
  std::optional<double> scale;
  std::optional<int> homography_inliers;
  std::vector<double> homography_indicator;  // eq. 21 per inlier
  // init::InitResult's diagnostics: the scale's measurements and which one was used, the gyro
  // bias before the initializer (the IMU-only phase's) and after, and per keyframe pair.
  std::optional<double> scale_eq8_m;
  std::optional<double> scale_plane_m;
  std::optional<double> scale_imu_m;
  std::optional<double> scale_imu_sigma_m;
  std::string scale_source;
  std::optional<Vec3> bias_gyro_before_radps;
  std::optional<Vec3> bias_gyro_radps;
  std::vector<init::PairDiagnostics> pairs;
};

// run.json "resets": a failure of the VIO phase (failure_detection.h) and the re-initialization
// that followed it.
struct ResetRecord {
  int64_t t_ns = 0;                  // the frame whose back-end step failed
  int64_t last_good_t_ns = 0;        // the frame whose state the dead reckoning continues from
  std::vector<std::string> reasons;  // failureReasonName() of every check that failed
  InitRecord reinit;                 // its success, attempts and window, as "init"
};

struct RunCounts {
  size_t imu_samples = 0;
  size_t stereo_frames = 0;
  size_t rtk_samples = 0;
  size_t keyframes = 0;
  size_t still_frames = 0;              // frames the zero-velocity detector found still
  size_t features_detected = 0;         // distinct feature ids
  size_t frames_without_later_imu = 0;  // states held at the last IMU sample
};

struct RunRecord {
  std::vector<NavState> trajectory;  // one per stereo frame
  std::vector<FrameStatsRow> frame_stats;
  std::vector<Phase> phases;
  InitRecord init;  // the first initialization; a re-initialization is in its ResetRecord
  std::vector<ResetRecord> resets;
  std::optional<imu::StaticAlignment> alignment;
  RunCounts counts;
  std::optional<int64_t> t_first_ns;  // first and last measurement
  std::optional<int64_t> t_last_ns;
  std::map<std::string, double> timing_ms;  // per stage
};

}  // namespace hvio::estimator
