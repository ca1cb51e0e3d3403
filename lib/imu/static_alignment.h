// Static-start alignment from the rest period on the ground: roll and pitch from the mean
// specific force, the gyroscope bias from the mean rate. Yaw is unobservable at rest and set to
// 0, the position to the origin: this defines the world frame of the IMU-only phase (gravity
// along -z, origin = body position at the start, x axis = the initial body heading projected on
// the horizontal plane).
#pragma once

#include <optional>
#include <vector>

#include "core/measurements.h"
#include "imu/imu_params.h"

namespace hvio::imu {

struct StaticAlignment {
  NavState state;  // at t_ns of the first sample: p = 0, v = 0, yaw = 0, biases
  // Spread of the samples about their mean, sqrt(mean |x - mean|^2) over the three axes.
  double gyro_std_radps = 0.0;
  double accel_std_mps2 = 0.0;
  size_t num_samples = 0;
  bool at_rest = false;  // both standard deviations within the params' limits
};

// Standard deviation (per axis) of the alignment's gyroscope bias at t_ns: the mean of its
// samples (their per-axis spread / sqrt(n), the rotor vibration included) and the bias random
// walk since the first sample (gyro_random_walk, rad / s^2 / sqrt(Hz)).
double gyroBiasSigmaRadps(const StaticAlignment& alignment, double gyro_random_walk, int64_t t_ns);

class StaticAligner {
 public:
  explicit StaticAligner(const ImuParams& params) : params_(params) {}

  // Collects a sample; returns true once the rest period (static_duration_s) is covered.
  bool add(const ImuSample& sample);
  bool ready() const;
  const std::vector<ImuSample>& samples() const { return samples_; }

  // Aligns from the samples so far (at least one); throws std::logic_error if there are none.
  StaticAlignment align() const;

 private:
  ImuParams params_;
  std::vector<ImuSample> samples_;
};

}  // namespace hvio::imu
