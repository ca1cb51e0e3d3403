#include "backend/pixel_deviation.h"

#include <cmath>

#include "backend/reprojection_factors.h"

namespace hvio::backend {

std::optional<StereoTriangulation> triangulateStereo(const Vec2& xy_left, const Vec2& xy_right,
                                                     const SE3& T_c1_c0, double f_px) {
  const Vec3 a = T_c1_c0.rotation() * Vec3(xy_left.x(), xy_left.y(), 1.0);
  const Vec3& t = T_c1_c0.translation();
  // The ray's points z a + t project onto the epipolar line through the images of a and t.
  const Vec3 line = a.cross(t);
  const double n2 = line.head<2>().squaredNorm();
  if (!(n2 > 0.0)) return std::nullopt;
  const Vec2 foot = xy_right - (line.head<2>().dot(xy_right) + line.z()) / n2 * line.head<2>();
  // z (a_xy - foot a_z) = foot t_z - t_xy: two consistent rows, solved in least squares.
  const Vec2 c = a.head<2>() - foot * a.z();
  const Vec2 d = foot * t.z() - t.head<2>();
  const double cc = c.squaredNorm();
  if (!(cc > 0.0)) return std::nullopt;
  const double z = c.dot(d) / cc;
  const Vec3 p_right = z * a + t;  // eq. 16
  if (!(z > 0.0) || !(p_right.z() > 0.0)) return std::nullopt;
  StereoTriangulation out;
  out.depth_m = z;
  out.sigma_px = f_px * (p_right.head<2>() / p_right.z() - xy_right).norm();  // eq. 17
  return out;
}

Vec3 motionFieldVelocity(const Vec3& p_c, const Vec3& v_cam_c, const Vec3& w_c) {
  return -v_cam_c - w_c.cross(p_c);
}

CameraMotion cameraMotion(const Quat& q_w_b, const Vec3& v_w_b, const Vec3& w_b_radps,
                          const SE3& T_b_c) {
  const Mat3 R_c_b = T_b_c.rotation().transpose();
  CameraMotion m;
  m.v_cam_c = R_c_b * (q_w_b.conjugate() * v_w_b + w_b_radps.cross(T_b_c.translation()));
  m.w_c = R_c_b * w_b_radps;
  return m;
}

double motionFieldSigmaPx(const Vec3& p_c, const CameraMotion& motion, const Vec2& xy_next,
                          double dt_s, double f_px) {
  const Vec3 v_c = motionFieldVelocity(p_c, motion.v_cam_c, motion.w_c);
  const Vec2 v_xy = normalizedProjectionJacobian(p_c) * v_c;     // eq. 11
  const Vec2 predicted = p_c.head<2>() / p_c.z() + v_xy * dt_s;  // eq. 19
  return f_px * (predicted - xy_next).norm();                    // eq. 20
}

double pooledSigmaPx(const std::vector<double>& model_px, double tracker_px) {
  double sum_sq = 0.0;
  for (const double m : model_px) sum_sq += m * m;
  const double mean_sq = model_px.empty() ? 0.0 : sum_sq / static_cast<double>(model_px.size());
  return std::sqrt(mean_sq + tracker_px * tracker_px);
}

}  // namespace hvio::backend
