#include "imu/pose_manifold.h"

#include "core/lie.h"

namespace hvio::imu {

namespace {

// Matrix of q (x) p as a function of p, both in x y z w order.
Mat4 quatLeftProductMatrix(const Quat& q) {
  Mat4 L;
  // clang-format off
  L <<  q.w(), -q.z(),  q.y(), q.x(),
        q.z(),  q.w(), -q.x(), q.y(),
       -q.y(),  q.x(),  q.w(), q.z(),
       -q.x(), -q.y(), -q.z(), q.w();
  // clang-format on
  return L;
}

}  // namespace

Mat4x3 quatPlusJacobian(const Quat& q) {
  // Exp(dtheta) ~ [dtheta / 2, 1].
  return 0.5 * quatLeftProductMatrix(q).leftCols<3>();
}

Mat3x4 quatMinusJacobian(const Quat& q) {
  // quatLeftProductMatrix is orthogonal for a unit q, so 2 * its transpose inverts the above.
  return 2.0 * quatLeftProductMatrix(q).transpose().topRows<3>();
}

bool PoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  Eigen::Map<const Vec3> p(x);
  Eigen::Map<const Quat> q(x + 3);
  Eigen::Map<const Vec6> d(delta);
  Eigen::Map<Vec3> p_out(x_plus_delta);
  Eigen::Map<Quat> q_out(x_plus_delta + 3);
  p_out = p + d.head<3>();
  q_out = (q * expQuat(d.tail<3>())).normalized();
  return true;
}

bool PoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, kPoseSize, 6, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topLeftCorner<3, 3>().setIdentity();
  J.bottomRightCorner<4, 3>() = quatPlusJacobian(Eigen::Map<const Quat>(x + 3));
  return true;
}

bool PoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Map<Vec6> out(y_minus_x);
  out.head<3>() = Eigen::Map<const Vec3>(y) - Eigen::Map<const Vec3>(x);
  out.tail<3>() =
      logQuat(Eigen::Map<const Quat>(x + 3).conjugate() * Eigen::Map<const Quat>(y + 3));
  return true;
}

bool PoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, kPoseSize, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topLeftCorner<3, 3>().setIdentity();
  J.bottomRightCorner<3, 4>() = quatMinusJacobian(Eigen::Map<const Quat>(x + 3));
  return true;
}

}  // namespace hvio::imu
