// Body velocity from the measured image velocities of ground features (paper III.E, eq. 9-14):
// the motion field of a static point on the plane n_c^T p_c = d seen by a moving camera,
// fitted to the front end's normalized velocities by Gauss-Newton with a Huber loss.
#pragma once

#include <optional>
#include <vector>

#include "core/lie.h"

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
// nullopt when fewer than min_features features are usable.
std::optional<Vec3> solveVelocity(const MotionFieldFrame& frame,
                                  const std::vector<FeatureVelocity>& features, const Vec3& v_init,
                                  double huber, int min_features);

}  // namespace hvio::init
