// Settings of the IMU module: gravity, bias repropagation and the static-start alignment.
// Noise densities are not here: they come from imu0/sensor.yaml (ImuCalibration).
#pragma once

#include "io/config.h"

namespace hvio::imu {

struct ImuParams {
  double gravity_mps2 = 9.81;  // world gravity is (0, 0, -gravity_mps2), DESIGN §5
  // Pre-integration is redone from the raw samples once the linearization bias is this far from
  // the current estimate; below it the first-order bias correction is accurate (Forster 2017
  // §VI.C: the correction is linear in the bias change).
  double repropagate_gyro_bias_radps = 0.01;
  double repropagate_accel_bias_mps2 = 0.1;
  // Static alignment: length of the rest period used at the start of the data.
  double static_duration_s = 1.0;
  // Above these sample standard deviations the start is not at rest; the alignment still runs
  // but is flagged (a warning and run.json counts).
  double static_max_gyro_std_radps = 0.02;
  double static_max_accel_std_mps2 = 0.2;
};

// Reads estimator.imu.*; throws InputError on values out of range.
ImuParams loadImuParams(const ConfigSection& section);

}  // namespace hvio::imu
