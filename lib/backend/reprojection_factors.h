// Ceres cost functions of the stereo visual residuals (VINS-Fusion's ProjectionOneFrameTwoCam,
// ProjectionTwoFrameOneCam and ProjectionTwoFrameTwoCam, with the extrinsics fixed to the
// calibration). A feature is an inverse depth rho along its bearing [x, y, 1] in the left camera
// of its anchor frame (its first observation in the window). Residuals are differences of
// undistorted normalized coordinates multiplied by sqrt_info = f / sigma_px, f the observing
// camera's focal length in pixels: one unit of residual is one sigma in that image.
#pragma once

#include <ceres/sized_cost_function.h>

#include "core/lie.h"
#include "core/types.h"
#include "imu/pose_manifold.h"

namespace hvio::backend {

using Mat26 = Eigen::Matrix<double, 2, 6>;

// d [x/z, y/z] / d p for p = [x, y, z] (paper eq. 11 with the velocity replaced by dp).
Mat23 normalizedProjectionJacobian(const Vec3& p);

// Residual 1 of paper III.F: anchor left -> anchor right (same time). Parameter: rho.
class StereoAnchorFactor : public ceres::SizedCostFunction<2, 1> {
 public:
  StereoAnchorFactor(const Vec2& xy_anchor, const Vec2& xy_right, const SE3& T_c1_c0,
                     double sqrt_info);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const Vec3 bearing_c0_;
  const Vec2 xy_right_;
  const SE3 T_c1_c0_;
  const double sqrt_info_;
};

// Residual 2 of paper III.F: anchor left (frame i) -> camera c of a later frame j, c the left or
// the right camera. Parameters: pose_i, pose_j (imu/pose_manifold.h), rho.
class TwoFrameFactor : public ceres::SizedCostFunction<2, imu::kPoseSize, imu::kPoseSize, 1> {
 public:
  TwoFrameFactor(const Vec2& xy_anchor, const Vec2& xy_j, const SE3& T_b_c0, const SE3& T_b_cj,
                 double sqrt_info);
  // Whitened residual and, when asked, its Jacobians w.r.t. the pose tangents [dp, dtheta] (right
  // perturbation) of frames i and j and w.r.t. rho.
  Vec2 residual(const SE3& T_w_bi, const SE3& T_w_bj, double rho, Mat26* d_r_d_i = nullptr,
                Mat26* d_r_d_j = nullptr, Vec2* d_r_d_rho = nullptr) const;
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const Vec3 bearing_c0_;
  const Vec2 xy_j_;
  const SE3 T_b_c0_;
  const SE3 T_cj_b_;
  const double sqrt_info_;
};

}  // namespace hvio::backend
