// Small SO(3)/SE(3) helpers on Eigen. Rotation vectors are axis * angle in radians; the
// tangent of SE(3) is ordered [rho (translation); phi (rotation)], as in Sola et al. 2018.
#pragma once

#include "core/types.h"

namespace hvio {

// Skew-symmetric matrix: hat(a) * b == a.cross(b).
Mat3 hat(const Vec3& v);

// Rotation matrix of a rotation vector (Rodrigues), exact near zero.
Mat3 expSO3(const Vec3& phi);
Quat expQuat(const Vec3& phi);

// Rotation vector of a rotation, angle in [0, pi].
Vec3 logSO3(const Mat3& R);
Vec3 logQuat(const Quat& q);

// Right Jacobian of SO(3): exp(phi + dphi) ~= exp(phi) * exp(Jr(phi) * dphi), and its inverse.
Mat3 rightJacobianSO3(const Vec3& phi);
Mat3 rightJacobianInvSO3(const Vec3& phi);

// Rigid transform T_a_b: maps b-coordinates to a-coordinates, p_a = R_a_b * p_b + t_a_b.
class SE3 {
 public:
  SE3() = default;
  SE3(const Quat& q, const Vec3& t) : q_(q.normalized()), t_(t) {}
  SE3(const Mat3& R, const Vec3& t) : q_(Quat(R).normalized()), t_(t) {}
  explicit SE3(const Mat4& T);

  static SE3 exp(const Vec6& xi);
  Vec6 log() const;

  const Quat& quat() const { return q_; }
  Mat3 rotation() const { return q_.toRotationMatrix(); }
  const Vec3& translation() const { return t_; }
  Mat4 matrix() const;

  SE3 inverse() const;
  SE3 operator*(const SE3& other) const { return SE3(q_ * other.q_, q_ * other.t_ + t_); }
  Vec3 operator*(const Vec3& p) const { return q_ * p + t_; }

 private:
  Quat q_ = Quat::Identity();
  Vec3 t_ = Vec3::Zero();
};

}  // namespace hvio
