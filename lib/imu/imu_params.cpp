#include "imu/imu_params.h"

namespace hvio::imu {

ImuParams loadImuParams(const ConfigSection& section) {
  ImuParams p;
  section.get("gravity_mps2", &p.gravity_mps2);
  section.get("repropagate_gyro_bias_radps", &p.repropagate_gyro_bias_radps);
  section.get("repropagate_accel_bias_mps2", &p.repropagate_accel_bias_mps2);
  section.get("static_duration_s", &p.static_duration_s);
  section.get("static_max_gyro_std_radps", &p.static_max_gyro_std_radps);
  section.get("static_max_accel_std_mps2", &p.static_max_accel_std_mps2);
  section.require("gravity_mps2", p.gravity_mps2 > 0.0, "must be > 0");
  section.require("repropagate_gyro_bias_radps", p.repropagate_gyro_bias_radps > 0.0,
                  "must be > 0");
  section.require("repropagate_accel_bias_mps2", p.repropagate_accel_bias_mps2 > 0.0,
                  "must be > 0");
  section.require("static_duration_s", p.static_duration_s > 0.0, "must be > 0");
  section.require("static_max_gyro_std_radps", p.static_max_gyro_std_radps > 0.0, "must be > 0");
  section.require("static_max_accel_std_mps2", p.static_max_accel_std_mps2 > 0.0, "must be > 0");
  return p;
}

}  // namespace hvio::imu
