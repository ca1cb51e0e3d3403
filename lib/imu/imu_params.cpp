#include "imu/imu_params.h"

namespace hvio::imu {

namespace {

void requirePositive(const ConfigSection& section, const std::string& key, double value) {
  if (!(value > 0.0)) throw section.error(key, "must be > 0");
}

}  // namespace

ImuParams loadImuParams(const ConfigSection& section) {
  ImuParams p;
  section.get("gravity_mps2", &p.gravity_mps2);
  section.get("repropagate_gyro_bias_radps", &p.repropagate_gyro_bias_radps);
  section.get("repropagate_accel_bias_mps2", &p.repropagate_accel_bias_mps2);
  section.get("static_duration_s", &p.static_duration_s);
  section.get("static_max_gyro_std_radps", &p.static_max_gyro_std_radps);
  section.get("static_max_accel_std_mps2", &p.static_max_accel_std_mps2);
  requirePositive(section, "gravity_mps2", p.gravity_mps2);
  requirePositive(section, "repropagate_gyro_bias_radps", p.repropagate_gyro_bias_radps);
  requirePositive(section, "repropagate_accel_bias_mps2", p.repropagate_accel_bias_mps2);
  requirePositive(section, "static_duration_s", p.static_duration_s);
  requirePositive(section, "static_max_gyro_std_radps", p.static_max_gyro_std_radps);
  requirePositive(section, "static_max_accel_std_mps2", p.static_max_accel_std_mps2);
  return p;
}

}  // namespace hvio::imu
