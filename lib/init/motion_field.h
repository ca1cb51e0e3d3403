// Body velocity from the measured image velocities of ground features (paper III.E, eq. 9-14):
// the motion field of a static point on the plane n_c^T p_c = d seen by a moving camera,
// fitted to the front end's normalized velocities by Gauss-Newton with a Huber loss.
#pragma once

#include <optional>
#include <vector>

#include "core/lie.h"
#include "imu/preintegration.h"

namespace hvio::init {

struct FeatureVelocity {
  Vec2 xy = Vec2::Zero();                 // normalized coordinates in the camera
  Vec2 velocity_xy_per_s = Vec2::Zero();  // measured
};

// The camera, the plane and the body motion the motion field depends on, except v_w_b.
struct MotionFieldFrame {
  SE3 T_w_b;
  SE3 T_b_c;
  Vec3 w_b_radps = Vec3::Zero();  // bias-corrected body rate
  Vec3 n_c = Vec3::UnitZ();       // plane: n_c^T p_c = d_m, n_c unit towards the plane
  double d_m = 1.0;
};

// Predicted normalized velocity of the feature at xy for body velocity v_w_b, and its
// derivative by v_w_b (the prediction is linear in v_w_b). nullopt if xy is not on the plane
// in front of the camera.
std::optional<Vec2> predictedFeatureVelocity(const MotionFieldFrame& frame, const Vec2& xy,
                                             const Vec3& v_w_b, Mat23* d_v_d_v_w_b = nullptr);

// Eq. 14 with a Huber loss (threshold in normalized units per second), started from v_init:
// nullopt when fewer than min_features features are usable. covariance (if not null): the
// solution's, sigma^2 (J^T W J)^-1 with sigma^2 the weighted residuals' variance (the features'
// noise only; the plane's and the attitude's errors are not in it).
std::optional<Vec3> solveVelocity(const MotionFieldFrame& frame,
                                  const std::vector<FeatureVelocity>& features, const Vec3& v_init,
                                  double huber, int min_features, Mat3* covariance = nullptr);

// The body velocity at the end of a feature-velocity interval. The front end's velocity is a
// backward difference over the interval from the previous frame, (xy(t) - xy(t - dt)) / dt: to
// second order the motion field at the interval's midpoint for the interval's mean rate and
// mean velocity, not the field at its end (at 1.5 m/s and 2 m/s^2 over 1.2 m, 50 ms apart, the
// two differ by 2-6 % of the speed). `T_w_b`, n_c, d_m: the body pose and the plane at the
// interval's end; `interval`: the IMU over it, corrected to the current biases. The mean
// velocity is v_w_b + c with c = -g dt / 2 + R_w_bp (dp / dt - dv) (the pre-integration's
// deltas, b_p the body at the interval's start), the midpoint attitude R_w_b Exp(-log(dq) / 2),
// the rate log(dq) / dt, and the midpoint's plane distance moves by the camera's displacement
// along the normal. nullopt and covariance as solveVelocity.
std::optional<Vec3> solveVelocityOverInterval(const MotionFieldFrame& end,
                                              const imu::PreintegratedDeltas& interval, double dt_s,
                                              const Vec3& g_w,
                                              const std::vector<FeatureVelocity>& features,
                                              const Vec3& v_init, double huber, int min_features,
                                              Mat3* covariance = nullptr);

}  // namespace hvio::init
