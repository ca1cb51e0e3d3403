// Zero-velocity detection (ZUPT): the rig is still when both the IMU and the images say so.
//   IMU: over the last window_s of samples, the spread of the gyroscope and of the accelerometer
//        about their means within the static alignment's limits, imu.static_max_* (a standing
//        consumer MEMS IMU shows about 0.004 rad/s and 0.03 m/s^2 of noise per sample at 200 Hz;
//        spinning rotors, a hand or any motion far more);
//   images: the median image speed of the tracked features below max_flow_px_per_s.
// Either alone is fooled: a rig moving at constant velocity has a still IMU, a camera over a
// textureless or moving scene may show no flow. While still, the pipeline holds the IMU-only
// position and zeroes its velocity, and the back end adds a zero-velocity factor on the frame
// (lib/estimator/README.md, Static start).
#pragma once

#include <cstdint>
#include <deque>

#include "core/measurements.h"
#include "frontend/frame_features.h"
#include "imu/imu_params.h"
#include "io/config.h"

namespace hvio::estimator {

// estimator.zero_velocity.*
struct ZeroVelocityParams {
  bool enabled = false;
  double window_s = 0.25;
  // 0.25 px per frame at 20 Hz (1.3 cm/s at 1 m above the ground): KLT on a still but noisy
  // image moves a track by up to 0.1 px per frame (2 px/s), which must not count as motion.
  double max_flow_px_per_s = 5.0;
  // Tracks the image test needs; with fewer the images cannot say the rig is still.
  int min_tracks = 10;
  // Deviation of the back end's zero-velocity factor, per axis.
  double sigma_mps = 0.01;
  // Deviation of the back end's factor that holds the position of a still frame at that of the
  // window frame before it when that one is still too, per axis; 0: no such factor.
  double position_sigma_m = 0.001;
};

ZeroVelocityParams loadZeroVelocityParams(const ConfigSection& section);

class ZeroVelocityDetector {
 public:
  // imu: the limits of its static alignment, and its duration: frames wait for the alignment
  // before they are processed, so the IMU may be that far past a frame asked about.
  ZeroVelocityDetector(const ZeroVelocityParams& params, const imu::ImuParams& imu);

  void addImu(const ImuSample& sample);
  // Whether the rig is still at the frame's time; the IMU must have been added up to it. False
  // while enabled is false or less than window_s of IMU has been seen.
  bool still(const frontend::FrameFeatures& frame) const;

 private:
  bool imuStill(int64_t t_ns) const;

  ZeroVelocityParams params_;
  double max_gyro_std_radps_;
  double max_accel_std_mps2_;
  double max_lag_s_;
  std::deque<ImuSample> samples_;  // the last window_s + max_lag_s
};

}  // namespace hvio::estimator
