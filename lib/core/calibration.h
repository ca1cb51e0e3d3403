// Sensor calibration of the rig: stereo cameras and RTK antenna relative to the IMU (body).
#pragma once

#include <optional>

#include "core/camera.h"
#include "core/lie.h"

namespace hvio {

struct CameraCalibration {
  CameraModel model;
  SE3 T_b_c;  // camera in body (EuRoC T_BS of camN/sensor.yaml)
  double rate_hz = 20.0;
};

// Continuous-time noise densities (Kalibr / EuRoC sensor.yaml convention).
struct ImuCalibration {
  SE3 T_b_s;  // IMU sensor in body; identity when the body is the IMU frame
  double rate_hz = 200.0;
  double gyro_noise_density = 1.6968e-4;  // rad / s / sqrt(Hz)
  double gyro_random_walk = 1.9393e-5;    // rad / s^2 / sqrt(Hz)
  double accel_noise_density = 2.0e-3;    // m / s^2 / sqrt(Hz)
  double accel_random_walk = 3.0e-3;      // m / s^3 / sqrt(Hz)
};

struct RtkCalibration {
  Vec3 p_b_antenna = Vec3::Zero();  // lever arm, translation of rtk0 T_BS
  double rate_hz = 10.0;
  // rtk0/sensor.yaml latency_s (hvio's key): each row is written this long after the time its
  // position holds; the evaluator moves the rows back by it.
  double latency_s = 0.0;
};

struct Calibration {
  CameraCalibration cam0;
  CameraCalibration cam1;
  ImuCalibration imu;
  std::optional<RtkCalibration> rtk;

  // Right camera in the left camera frame.
  SE3 T_c0_c1() const { return cam0.T_b_c.inverse() * cam1.T_b_c; }
};

}  // namespace hvio
