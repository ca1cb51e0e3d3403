// Ceres cost function of a pre-integrated IMU term between keyframes i and j (Forster 2017 eq.
// 45 with VINS-Mono's bias residual), analytic Jacobians. Parameter blocks (see pose_manifold.h):
// pose_i [p_w_bi, q_w_bi], speed_bias_i [v_w_bi, bg_i, ba_i], pose_j, speed_bias_j. The residual
// [r_p, r_theta, r_v, r_bg, r_ba] is whitened by the pre-integration covariance.
#pragma once

#include <memory>

#include <ceres/sized_cost_function.h>

#include "imu/pose_manifold.h"
#include "imu/preintegration.h"

namespace hvio::imu {

// Full 15-dimensional navigation state of one keyframe, for evaluating the residual directly.
struct KeyframeState {
  Vec3 p_w_b = Vec3::Zero();
  Quat q_w_b = Quat::Identity();
  Vec3 v_w_b = Vec3::Zero();
  ImuBias bias;
};

// Unwhitened residual; optionally its Jacobians w.r.t. the tangent [dp, dtheta, dv, dbg, dba] of
// state i and of state j (right perturbations of the rotations).
Vec15 imuResidual(const Preintegration& preintegration, const Vec3& g_w, const KeyframeState& i,
                  const KeyframeState& j, Mat15* d_r_d_i = nullptr, Mat15* d_r_d_j = nullptr);

class ImuFactor
    : public ceres::SizedCostFunction<15, kPoseSize, kSpeedBiasSize, kPoseSize, kSpeedBiasSize> {
 public:
  // Keeps a pointer: the pre-integration must outlive the factor (it may be repropagated).
  ImuFactor(const Preintegration* preintegration, const Vec3& g_w);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const Preintegration* preintegration_;
  const Vec3 g_w_;
};

}  // namespace hvio::imu
