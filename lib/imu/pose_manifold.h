// Ceres manifold of a pose parameter block [p_x, p_y, p_z, q_x, q_y, q_z, q_w] (Eigen quaternion
// memory order) with the tangent [dp, dtheta] and the right rotation perturbation
// q * Exp(dtheta), the convention of every analytic Jacobian in hvio.
#pragma once

#include <ceres/manifold.h>

#include "core/types.h"

namespace hvio::imu {

inline constexpr int kPoseSize = 7;
inline constexpr int kSpeedBiasSize = 9;  // [v_w_b, bias_gyro, bias_accel]

using Mat4x3 = Eigen::Matrix<double, 4, 3>;
using Mat3x4 = Eigen::Matrix<double, 3, 4>;

// d q / d dtheta of q * Exp(dtheta) at dtheta = 0, rows in x y z w order.
Mat4x3 quatPlusJacobian(const Quat& q);
// A left inverse of quatPlusJacobian: d dtheta / d q along the unit sphere.
Mat3x4 quatMinusJacobian(const Quat& q);

class PoseManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kPoseSize; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

}  // namespace hvio::imu
