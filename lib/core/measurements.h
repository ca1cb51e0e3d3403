// Sensor measurements and ground-truth states as they flow from a dataset to the estimator.
#pragma once

#include <cstdint>

#include <opencv2/core/mat.hpp>

#include "core/types.h"

namespace hvio {

// One IMU reading in the IMU (= body) frame, bias and noise included.
struct ImuSample {
  int64_t t_ns = 0;
  Vec3 w_b_radps = Vec3::Zero();  // angular rate of the body, in the body frame
  Vec3 a_b_mps2 = Vec3::Zero();   // specific force, in the body frame
};

// A synchronised stereo pair: 8-bit grayscale images taken at the same time.
struct StereoFrame {
  int64_t t_ns = 0;
  cv::Mat left;
  cv::Mat right;
};

// GNSS fix quality as in NMEA GGA.
enum class RtkFix : int { kNone = 0, kSingle = 1, kDgps = 2, kFixed = 4, kFloat = 5 };

// One RTK solution of the antenna position (WGS84 geodetic).
struct RtkSample {
  int64_t t_ns = 0;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double altitude_m = 0.0;
  int fix = static_cast<int>(RtkFix::kFixed);
  Vec3 std_enu_m = Vec3::Zero();  // standard deviation east, north, up
};

// Full navigation state of the body in the world frame (EuRoC ground-truth columns).
struct NavState {
  int64_t t_ns = 0;
  Vec3 p_w_b = Vec3::Zero();
  Quat q_w_b = Quat::Identity();
  Vec3 v_w_b = Vec3::Zero();
  Vec3 bias_gyro_radps = Vec3::Zero();
  Vec3 bias_accel_mps2 = Vec3::Zero();
};

}  // namespace hvio
