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
                                  double huber, int min_features, Mat3* covariance) {
  // The weighted normal equations at v_w_b, their weighted squared residuals and the features
  // used.
  Mat3 A;
  Vec3 b;
  double weighted_r2 = 0.0;
  int used = 0;
  const auto linearize = [&](const Vec3& v_w_b) {
    A.setZero();
    b.setZero();
    weighted_r2 = 0.0;
    used = 0;
    for (const FeatureVelocity& f : features) {
      Mat23 J;
      const std::optional<Vec2> predicted = predictedFeatureVelocity(frame, f.xy, v_w_b, &J);
      if (!predicted) continue;
      ++used;
      const Vec2 r = f.velocity_xy_per_s - *predicted;
      const double weight = r.norm() <= huber ? 1.0 : huber / r.norm();
      A += weight * J.transpose() * J;
      b += weight * J.transpose() * r;
      weighted_r2 += weight * r.squaredNorm();
    }
  };
  Vec3 v_w_b = v_init;
  // Linear in v_w_b: each step is the exact weighted least-squares solution for the current
  // Huber weights, so a few re-weightings converge.
  for (int iteration = 0; iteration < 4; ++iteration) {
    linearize(v_w_b);
    if (used < min_features) return std::nullopt;
    v_w_b += A.ldlt().solve(b);
  }
  if (covariance) {
    linearize(v_w_b);
    if (used < min_features) return std::nullopt;
    *covariance = weighted_r2 / static_cast<double>(2 * used - 3) * A.inverse();
  }
  return v_w_b;
}

std::optional<Vec3> solveVelocityOverInterval(const MotionFieldFrame& end,
                                              const imu::PreintegratedDeltas& interval, double dt_s,
                                              const Vec3& g_w,
                                              const std::vector<FeatureVelocity>& features,
                                              const Vec3& v_init, double huber, int min_features,
                                              Mat3* covariance) {
  const Vec3 log_q_bp_b = logQuat(interval.q_i_j);
  const Quat q_w_b = end.T_w_b.quat();
  const Vec3 c_mean = -0.5 * dt_s * g_w +
                      q_w_b * interval.q_i_j.conjugate() * (interval.p_i_j / dt_s - interval.v_i_j);
  const Quat q_w_b_mid = q_w_b * expQuat(-0.5 * log_q_bp_b);
  const SE3 T_w_c_end = end.T_w_b * end.T_b_c;
  const Vec3 n_w = T_w_c_end.rotation() * end.n_c;
  std::vector<FeatureVelocity> at_midpoint;
  for (const FeatureVelocity& f : features) {
    at_midpoint.push_back({f.xy - 0.5 * dt_s * f.velocity_xy_per_s, f.velocity_xy_per_s});
  }
  // The midpoint's position depends on the unknown velocity, through the plane distance only
  // (a few percent of it): solved twice, the second time at the first solution's midpoint.
  Vec3 v_mean = v_init + c_mean;
  for (int pass = 0; pass < 2; ++pass) {
    MotionFieldFrame mid = end;
    mid.T_w_b = SE3(q_w_b_mid, end.T_w_b.translation() - 0.5 * dt_s * v_mean);
    mid.w_b_radps = log_q_bp_b / dt_s;
    const SE3 T_w_c_mid = mid.T_w_b * end.T_b_c;
    mid.n_c = T_w_c_mid.rotation().transpose() * n_w;
    mid.d_m = end.d_m + n_w.dot(T_w_c_end.translation() - T_w_c_mid.translation());
    const auto v = solveVelocity(mid, at_midpoint, v_mean, huber, min_features, covariance);
    if (!v) return std::nullopt;
    v_mean = *v;
  }
  return Vec3(v_mean - c_mean);
}

}  // namespace hvio::init
