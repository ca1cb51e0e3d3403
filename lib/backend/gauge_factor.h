// The priors of the first window, before a marginalization prior exists; marginalized with the
// oldest frame, they pass into the prior.
// - The 4-DoF gauge of visual-inertial odometry: the position and the yaw of the world are not
//   observable (gravity fixes roll and pitch), so a stiff prior holds the oldest pose's position
//   and yaw at their initialized values and leaves its roll and pitch to the IMU and the images.
//   Holding the whole pose instead would keep the initializer's tilt error forever.
// - The biases: over a one-second window of a vertical climb a tilt and a horizontal
//   accelerometer bias explain the same specific force (g * tilt); without a prior the solve
//   trades one for the other (a 7 degree tilt against a 1.2 m/s^2 bias was seen). The prior is
//   the initializer's biases with the sensor's turn-on bias spread as the deviation.
#pragma once

#include <ceres/autodiff_cost_function.h>

#include "core/types.h"

namespace hvio::backend {

// Yaw of a rotation (Z-Y-X Euler angles), from a quaternion [x, y, z, w].
template <typename T>
T yawOf(const T* q) {
  using std::atan2;
  return atan2(T(2) * (q[3] * q[2] + q[0] * q[1]), T(1) - T(2) * (q[1] * q[1] + q[2] * q[2]));
}

class GaugeResidual {
 public:
  // sigma_m, sigma_rad: how stiffly position and yaw are held.
  GaugeResidual(const double* pose, double sigma_m, double sigma_rad)
      : p0_(pose[0], pose[1], pose[2]),
        yaw0_(yawOf(pose + 3)),
        sigma_m_(sigma_m),
        sigma_rad_(sigma_rad) {}

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    using std::atan2;
    using std::cos;
    using std::sin;
    for (int k = 0; k < 3; ++k) residual[k] = (pose[k] - T(p0_[k])) / T(sigma_m_);
    const T dyaw = yawOf(pose + 3) - T(yaw0_);
    residual[3] = atan2(sin(dyaw), cos(dyaw)) / T(sigma_rad_);
    return true;
  }

  static ceres::CostFunction* create(const double* pose, double sigma_m, double sigma_rad) {
    return new ceres::AutoDiffCostFunction<GaugeResidual, 4, 7>(
        new GaugeResidual(pose, sigma_m, sigma_rad));
  }

 private:
  Vec3 p0_;
  double yaw0_;
  double sigma_m_;
  double sigma_rad_;
};

// Prior on a speed-bias block [v, bg, ba] on its biases only.
class BiasPriorResidual {
 public:
  BiasPriorResidual(const double* speed_bias, double sigma_gyro_radps, double sigma_accel_mps2)
      : sigma_gyro_radps_(sigma_gyro_radps), sigma_accel_mps2_(sigma_accel_mps2) {
    for (int k = 0; k < 6; ++k) b0_[k] = speed_bias[3 + k];
  }

  template <typename T>
  bool operator()(const T* speed_bias, T* residual) const {
    for (int k = 0; k < 3; ++k) {
      residual[k] = (speed_bias[3 + k] - T(b0_[k])) / T(sigma_gyro_radps_);
      residual[3 + k] = (speed_bias[6 + k] - T(b0_[3 + k])) / T(sigma_accel_mps2_);
    }
    return true;
  }

  static ceres::CostFunction* create(const double* speed_bias, double sigma_gyro_radps,
                                     double sigma_accel_mps2) {
    return new ceres::AutoDiffCostFunction<BiasPriorResidual, 6, 9>(
        new BiasPriorResidual(speed_bias, sigma_gyro_radps, sigma_accel_mps2));
  }

 private:
  double b0_[6] = {};
  double sigma_gyro_radps_;
  double sigma_accel_mps2_;
};

}  // namespace hvio::backend
