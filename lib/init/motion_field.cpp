#include "init/motion_field.h"

namespace hvio::init {

std::optional<Vec2> predictedFeatureVelocity(const MotionFieldFrame& frame, const Vec2& xy,
                                             const Vec3& v_w_b, Mat23* d_v_d_v_w_b) {
  const Vec3 p_bar(xy.x(), xy.y(), 1.0);
  const double n_dot_p = frame.n_c.dot(p_bar);
  if (!(n_dot_p > 0.0 && frame.d_m > 0.0)) return std::nullopt;
  const double z = frame.d_m / n_dot_p;  // depth of the ray's intersection with the plane
  const Vec3 p_c = z * p_bar;
  const Mat3 R_c_b = frame.T_b_c.rotation().transpose();
  const Mat3 R_c_w = R_c_b * frame.T_w_b.rotation().transpose();
  // Eq. 13: velocity of the camera origin, the body's plus the lever arm's rotation, here in the
  // body frame (the lever arm p_b_c is the camera's position in the body).
  const Vec3 v_cam_lever_b = frame.w_b_radps.cross(frame.T_b_c.translation());
  const Vec3 w_c = R_c_b * frame.w_b_radps;
  // Eq. 18: a static point moves in the camera frame opposite to the camera's velocity and
  // rotation, v_c = -v_cam_in_c - w_c x p_c. The paper's eq. 12 drops the rotation for a
  // vertical take-off; the full rigid motion field reduces to it for w = 0.
  const Vec3 v_c = -R_c_w * v_w_b - R_c_b * v_cam_lever_b - w_c.cross(p_c);
  // Eq. 11: the derivative of [x / z, y / z] along v_c.
  Mat23 B;
  B << 1.0 / z, 0.0, -p_c.x() / (z * z), 0.0, 1.0 / z, -p_c.y() / (z * z);
  if (d_v_d_v_w_b) *d_v_d_v_w_b = -B * R_c_w;
  return Vec2(B * v_c);
}

std::optional<Vec3> solveVelocity(const MotionFieldFrame& frame,
                                  const std::vector<FeatureVelocity>& features, const Vec3& v_init,
                                  double huber, int min_features) {
  Vec3 v_w_b = v_init;
  // Linear in v_w_b: each step is the exact weighted least-squares solution for the current
  // Huber weights, so a few re-weightings converge.
  for (int iteration = 0; iteration < 4; ++iteration) {
    Mat3 A = Mat3::Zero();
    Vec3 b = Vec3::Zero();
    int used = 0;
    for (const FeatureVelocity& f : features) {
      Mat23 J;
      const std::optional<Vec2> predicted = predictedFeatureVelocity(frame, f.xy, v_w_b, &J);
      if (!predicted) continue;
      ++used;
      const Vec2 r = f.velocity_xy_per_s - *predicted;
      const double weight = r.norm() <= huber ? 1.0 : huber / r.norm();
      A += weight * J.transpose() * J;
      b += weight * J.transpose() * r;
    }
    if (used < min_features) return std::nullopt;
    v_w_b += A.ldlt().solve(b);
  }
  return v_w_b;
}

}  // namespace hvio::init
