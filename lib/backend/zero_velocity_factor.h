// The factors of a frame the estimator found still (ZUPT, estimator/zero_velocity.h): its
// velocity is zero to sigma_mps per axis, and its position that of the window frame before it,
// if that one is still too, to sigma_m per axis. The IMU factor between two still frames with
// zero velocity at both ends holds their positions together only as well as the accelerometer's
// noise integrated over the time between them (several millimetres over a few seconds).
#pragma once

#include <ceres/autodiff_cost_function.h>

namespace hvio::backend {

class ZeroVelocityResidual {
 public:
  explicit ZeroVelocityResidual(double sigma_mps) : sigma_mps_(sigma_mps) {}

  template <typename T>
  bool operator()(const T* speed_bias, T* residual) const {
    for (int k = 0; k < 3; ++k) residual[k] = speed_bias[k] / T(sigma_mps_);
    return true;
  }

  static ceres::CostFunction* create(double sigma_mps) {
    return new ceres::AutoDiffCostFunction<ZeroVelocityResidual, 3, 9>(
        new ZeroVelocityResidual(sigma_mps));
  }

 private:
  double sigma_mps_;
};

class PositionHoldResidual {
 public:
  explicit PositionHoldResidual(double sigma_m) : sigma_m_(sigma_m) {}

  template <typename T>
  bool operator()(const T* pose_before, const T* pose, T* residual) const {
    for (int k = 0; k < 3; ++k) residual[k] = (pose[k] - pose_before[k]) / T(sigma_m_);
    return true;
  }

  static ceres::CostFunction* create(double sigma_m) {
    return new ceres::AutoDiffCostFunction<PositionHoldResidual, 3, 7, 7>(
        new PositionHoldResidual(sigma_m));
  }

 private:
  double sigma_m_;
};

}  // namespace hvio::backend
