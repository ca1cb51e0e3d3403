// Metric scale of the homography chain from the IMU alone (hvio's, estimator.init.scale_source:
// imu): the up-to-scale camera positions of the window aligned with the pre-integrated position
// and velocity deltas, as VINS-Mono's visual-inertial alignment (LinearAlignment) does, with
// gravity known (the IMU-only phase's world, whose attitudes the chain keeps). It needs no stereo
// point, so it serves where too few are seen for PnP or the plane distances; it needs the window
// to accelerate: at a constant velocity the scale and the velocities trade off exactly.
#pragma once

#include <optional>
#include <vector>

#include "core/types.h"
#include "imu/preintegration.h"
#include "init/window_frame.h"

namespace hvio::init {

struct ImuScale {
  double s_m = 0.0;      // the chain's scale: keyframe 0's camera distance to the plane
  double sigma_m = 0.0;  // its standard deviation, from the fit's residuals
};

// p_c0_ck_unit[k]: camera k's position minus camera 0's in the world at scale 1 (so p_w_ck =
// p_w_c0 + s p_c0_ck_unit[k]); q_w_b[k]: the chain's body attitudes; t_b_c: cam0 in the body;
// window[k].imu_from_previous (k >= 1) corrected to `bias`; g_w: world gravity. Unknowns: s and
// every keyframe's velocity, from
//   s (p_j - p_i) - dt v_i = g dt^2 / 2 + R_w_bi alpha_ij + (R_w_bj - R_w_bi) t_b_c,
//   v_j - v_i = g dt + R_w_bi beta_ij,
// solved by linear least squares. nullopt when they do not determine s at all (rank deficient:
// an exactly constant velocity) or s is not positive. With noisy data a window that hardly
// accelerates is full rank with a large sigma_m: the caller's gate on it is the real test.
std::optional<ImuScale> alignScaleWithImu(const std::vector<Vec3>& p_c0_ck_unit,
                                          const std::vector<Quat>& q_w_b, const Vec3& t_b_c,
                                          const std::vector<WindowFrame>& window,
                                          const imu::ImuBias& bias, const Vec3& g_w);

}  // namespace hvio::init
