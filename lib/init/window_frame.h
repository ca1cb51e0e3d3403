// One stereo frame as the initializer and the sliding-window back end see it: the front end's
// observations, the current state estimate and the IMU between it and the previous frame of the
// window.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "core/measurements.h"
#include "frontend/frame_features.h"
#include "imu/preintegration.h"

namespace hvio::init {

// The estimator found the rig still at a frame (estimator.zero_velocity): the back end holds its
// velocity at zero to velocity_sigma_mps and, when the window frame before it is still too and
// so was every frame between them (since_previous), its position at that frame's to
// position_sigma_m per axis (0: not).
struct Stillness {
  double velocity_sigma_mps = 0.01;
  double position_sigma_m = 0.0;
  bool since_previous = true;
};

struct WindowFrame {
  int64_t t_ns = 0;
  frontend::FrameFeatures features;
  // The estimate at t_ns: IMU-only dead reckoning before initialization (paper Fig. 2, green),
  // then the initializer's and the back end's. Its biases are the current bias estimate.
  NavState state;
  // Standard deviation (per axis) of state.bias_gyro_radps: at the first initialization from a
  // start at rest, the static alignment's mean over its samples grown by the bias random walk
  // since; 0 (not known) otherwise, e.g. after a reset.
  double bias_gyro_sigma_radps = 0.0;
  // Standard deviation of state.v_w_b per world axis, known at the same times: the dead
  // reckoning's from the static alignment (imu::deadReckoningVelocitySigmaMps); 0 otherwise.
  Vec3 velocity_sigma_mps = Vec3::Zero();
  // Still at t_ns (Stillness); none otherwise.
  std::optional<Stillness> still;
  // Pre-integrated IMU over the interval the front end measures the feature velocities on, from
  // the previous stereo frame to t_ns (at the state's biases); null when the IMU does not cover
  // it. The image velocity is a backward difference over that interval, so the motion field
  // (paper eq. 9-14) is evaluated at its midpoint with the interval's mean rate and mean
  // velocity; the rate at the instant t_ns also carries the rotor vibration (tens of Hz), which
  // the image motion averages out.
  std::shared_ptr<imu::Preintegration> imu_over_feature_interval;
  // Pre-integrated IMU from the previous frame of the window to this one; null for the first.
  std::shared_ptr<imu::Preintegration> imu_from_previous;
};

}  // namespace hvio::init
