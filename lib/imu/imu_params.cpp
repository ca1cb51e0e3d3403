#include "imu/imu_params.h"

namespace hvio::imu {

ImuParams loadImuParams(const ConfigSection& section) {
  ImuParams p;
  section.get("gravity_mps2", &p.gravity_mps2, greaterThan(0.0));
  section.get("repropagate_gyro_bias_radps", &p.repropagate_gyro_bias_radps, greaterThan(0.0));
  section.get("repropagate_accel_bias_mps2", &p.repropagate_accel_bias_mps2, greaterThan(0.0));
  section.get("static_duration_s", &p.static_duration_s, greaterThan(0.0));
  section.get("static_max_gyro_std_radps", &p.static_max_gyro_std_radps, greaterThan(0.0));
  section.get("static_max_accel_std_mps2", &p.static_max_accel_std_mps2, greaterThan(0.0));
  return p;
}

}  // namespace hvio::imu
