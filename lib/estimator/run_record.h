// Everything a run produces before it is written to RUN_DIR (run_outputs.h).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/measurements.h"
#include "frontend/frame_features.h"
#include "imu/static_alignment.h"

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
};

struct RunCounts {
  size_t imu_samples = 0;
  size_t stereo_frames = 0;
  size_t rtk_samples = 0;
  size_t keyframes = 0;
  size_t features_detected = 0;         // distinct feature ids
  size_t frames_without_later_imu = 0;  // states held at the last IMU sample
};

struct RunRecord {
  std::vector<NavState> trajectory;  // one per stereo frame
  std::vector<FrameStatsRow> frame_stats;
  std::vector<Phase> phases;
  std::optional<imu::StaticAlignment> alignment;
  RunCounts counts;
  std::optional<int64_t> t_first_ns;  // first and last measurement
  std::optional<int64_t> t_last_ns;
  std::map<std::string, double> timing_ms;  // per stage
};

}  // namespace hvio::estimator
