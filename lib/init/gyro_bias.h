// Gyroscope bias from the visual rotations of a window (as VINS-Mono's solveGyroscopeBias): the
// bias that makes the pre-integrated delta rotations, corrected to first order, agree with the
// relative body rotations of consecutive keyframes in the least-squares sense.
#pragma once

#include <vector>

#include "core/types.h"
#include "init/window_frame.h"

namespace hvio::init {

// q_w_b[k]: the visual body attitude of window[k]; window[k].imu_from_previous for k >= 1.
Vec3 solveGyroBias(const std::vector<Quat>& q_w_b, const std::vector<WindowFrame>& window);

}  // namespace hvio::init
