// Gyroscope bias from the visual rotations of a window (as VINS-Mono's solveGyroscopeBias): the
// bias that makes the pre-integrated delta rotations, corrected to first order, agree with the
// relative body rotations of consecutive keyframes in the least-squares sense; optionally with the
// IMU-only phase's bias (the static alignment's) as a prior, each weighted by its information.
#pragma once

#include <optional>
#include <vector>

#include "core/types.h"
#include "init/window_frame.h"

namespace hvio::init {

// Standard deviations (per axis) of the prior on window.front().state.bias_gyro_radps and of one
// keyframe pair's visual rotation.
struct GyroBiasPrior {
  double bias_sigma_radps = 0.0;
  double rotation_sigma_rad = 0.0;
};

// q_w_b[k]: the visual body attitude of window[k]; window[k].imu_from_previous for k >= 1. Without
// a prior the bias of the rotations alone (VINS-Mono); with one, the minimum of
// sum_k |r_k(b)|^2 / rotation_sigma^2 + |b - b_0|^2 / bias_sigma^2.
Vec3 solveGyroBias(const std::vector<Quat>& q_w_b, const std::vector<WindowFrame>& window,
                   const std::optional<GyroBiasPrior>& prior = std::nullopt);

}  // namespace hvio::init
