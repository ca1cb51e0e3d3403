// The paper's dynamic pixel deviation (III.F): how far, in pixels, a feature's measurement is
// from where the stereo geometry (residual type 1, eq. 15-17) or the estimated camera motion
// (type 2, eq. 18-20) puts it. The visual residuals are weighted by 1 / sigma (VINS-Fusion uses a
// constant 1.5 px).
#pragma once

#include <optional>
#include <vector>

#include "core/lie.h"
#include "core/types.h"

namespace hvio::backend {

struct StereoTriangulation {
  double depth_m = 0.0;  // z of the point in the left camera
  double sigma_px = 0.0;
};

// Depth of the left ray's point whose right projection is the closest to the measured right
// point (the foot of the measurement on the epipolar line), and the pixel deviation of the
// measurement from that projection. Generalizes eq. 15-17 to the calibrated, unrectified pair:
// for a rectified one (T_c1_c0 = [I, (-b_l, 0, 0)]) the foot has the measured x, the depth is
// eq. 15, the point in the right camera eq. 16 and sigma eq. 17 (f times the vertical
// disparity). xy_* are undistorted normalized coordinates, f_px the right camera's focal length.
// Empty when the rays do not meet in front of both cameras.
std::optional<StereoTriangulation> triangulateStereo(const Vec2& xy_left, const Vec2& xy_right,
                                                     const SE3& T_c1_c0, double f_px);

// Velocity of a point in the camera frame from the camera's own motion (eq. 18):
// v_c = -v_cam_c - w_c x p_c, with v_cam_c the velocity of the camera origin and w_c its angular
// rate, both expressed in the camera frame.
Vec3 motionFieldVelocity(const Vec3& p_c, const Vec3& v_cam_c, const Vec3& w_c);

// Camera velocity and angular rate in camera frame from the body state (eq. 13 with the lever
// arm, rotated into the camera as in eq. 12): v_cam_c = R_c_b (R_b_w v_w_b + w_b x t_b_c).
struct CameraMotion {
  Vec3 v_cam_c = Vec3::Zero();
  Vec3 w_c = Vec3::Zero();
};
CameraMotion cameraMotion(const Quat& q_w_b, const Vec3& v_w_b, const Vec3& w_b_radps,
                          const SE3& T_b_c);

// Type-2 pixel deviation (eq. 19-20): the feature at p_c (anchor camera frame k) predicted over
// dt_s with the normalized velocity of eq. 11 from eq. 18, against its measured normalized
// position xy_next at k+1; f_px the camera's focal length.
double motionFieldSigmaPx(const Vec3& p_c, const CameraMotion& motion, const Vec2& xy_next,
                          double dt_s, double f_px);

// The predicted variant's deviation of a track (README.md, "Pixel deviation"): the model's
// deviations of its observations (each frozen when it first entered a solve) pooled as their
// root mean square, plus the tracker's noise in quadrature:
// sigma = sqrt(mean(model_px^2) + tracker_px^2); tracker_px alone without any.
double pooledSigmaPx(const std::vector<double>& model_px, double tracker_px);

}  // namespace hvio::backend
