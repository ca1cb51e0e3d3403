// Static-start alignment from the rest period on the ground: roll and pitch from the mean
// specific force, the gyroscope bias from the mean rate. Yaw is unobservable at rest and set to
// 0, the position to the origin: this defines the world frame of the IMU-only phase (gravity
// along -z, origin = body position at the start, x axis = the initial body heading projected on
// the horizontal plane).
#pragma once

#include <optional>
#include <vector>

#include "core/calibration.h"
#include "core/measurements.h"
#include "imu/imu_params.h"

namespace hvio::imu {

struct StaticAlignment {
  NavState state;        // at t_ns of the first sample: p = 0, v = 0, yaw = 0, biases
  int64_t t_end_ns = 0;  // the last sample's time
  // Spread of the samples about their mean, sqrt(mean |x - mean|^2) over the three axes.
  double gyro_std_radps = 0.0;
  double accel_std_mps2 = 0.0;
  size_t num_samples = 0;
  bool at_rest = false;  // both standard deviations within the params' limits
};

// Standard deviation (per axis) of the alignment's gyroscope bias at t_ns: the mean of its
// samples (their per-axis spread / sqrt(n), the rotor vibration included) and the bias random
// walk away from that mean (gyro_random_walk, rad / s^2 / sqrt(Hz)): a third of the rest's
// duration, then the time since its end.
double gyroBiasSigmaRadps(const StaticAlignment& alignment, double gyro_random_walk, int64_t t_ns);

// Standard deviation of the IMU-only dead reckoning's velocity at t_ns, per world axis (x, y
// horizontal, z vertical), propagated from the alignment at rest: its mean specific force's
// error (tilt and vertical bias) times t, its mean rate's error tilting gravity (g sigma t^2 / 2,
// horizontal), the bias random walks' drift from the rest's means, and the noise densities and
// random walks of `noise` integrated over t, with t from the alignment's last sample (over the
// rest the means absorb the noise: the velocity error is zero at its end).
Vec3 deadReckoningVelocitySigmaMps(const StaticAlignment& alignment, const ImuCalibration& noise,
                                   double gravity_mps2, int64_t t_ns);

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
