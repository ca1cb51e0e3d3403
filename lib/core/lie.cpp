#include "core/lie.h"

#include <cmath>

namespace hvio {
namespace {

constexpr double kSmallAngle = 1e-8;

// Left Jacobian of SO(3) (V in exp of SE(3)), Jl(phi) = Jr(-phi).
Mat3 leftJacobianSO3(const Vec3& phi) { return rightJacobianSO3(-phi); }

}  // namespace

Mat3 hat(const Vec3& v) {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Mat3 expSO3(const Vec3& phi) { return expQuat(phi).toRotationMatrix(); }

Quat expQuat(const Vec3& phi) {
  const double theta = phi.norm();
  if (theta < kSmallAngle) {
    const Vec3 half = 0.5 * phi;
    return Quat(1.0, half.x(), half.y(), half.z()).normalized();
  }
  const Vec3 axis = phi / theta;
  return Quat(Eigen::AngleAxisd(theta, axis));
}

Vec3 logSO3(const Mat3& R) { return logQuat(Quat(R)); }

Vec3 logQuat(const Quat& q_in) {
  Quat q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // shortest rotation, angle in [0, pi]
  const double sin_half = q.vec().norm();
  if (sin_half < kSmallAngle) return 2.0 * q.vec() / q.w();
  const double theta = 2.0 * std::atan2(sin_half, q.w());
  return theta * q.vec() / sin_half;
}

Mat3 rightJacobianSO3(const Vec3& phi) {
  const double theta = phi.norm();
  const Mat3 K = hat(phi);
  if (theta < 1e-5) return Mat3::Identity() - 0.5 * K + K * K / 6.0;
  const double theta2 = theta * theta;
  return Mat3::Identity() - (1.0 - std::cos(theta)) / theta2 * K +
         (theta - std::sin(theta)) / (theta2 * theta) * K * K;
}

Mat3 rightJacobianInvSO3(const Vec3& phi) {
  const double theta = phi.norm();
  const Mat3 K = hat(phi);
  if (theta < 1e-5) return Mat3::Identity() + 0.5 * K + K * K / 12.0;
  const double theta2 = theta * theta;
  const double coeff = 1.0 / theta2 - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Mat3::Identity() + 0.5 * K + coeff * K * K;
}

SE3::SE3(const Mat4& T) : SE3(Mat3(T.topLeftCorner<3, 3>()), Vec3(T.topRightCorner<3, 1>())) {}

SE3 SE3::exp(const Vec6& xi) {
  const Vec3 rho = xi.head<3>();
  const Vec3 phi = xi.tail<3>();
  return SE3(expQuat(phi), leftJacobianSO3(phi) * rho);
}

Vec6 SE3::log() const {
  const Vec3 phi = logQuat(q_);
  // Jl(phi)^-1 = Jr(-phi)^-1.
  Vec6 xi;
  xi.head<3>() = rightJacobianInvSO3(-phi) * t_;
  xi.tail<3>() = phi;
  return xi;
}

Mat4 SE3::matrix() const {
  Mat4 T = Mat4::Identity();
  T.topLeftCorner<3, 3>() = rotation();
  T.topRightCorner<3, 1>() = t_;
  return T;
}

SE3 SE3::inverse() const {
  const Quat q_inv = q_.conjugate();
  return SE3(q_inv, -(q_inv * t_));
}

}  // namespace hvio
