// Adds sensor noise to exact IMU samples the way the continuous model of imu0/sensor.yaml
// describes it: white noise of density sigma (std sigma / sqrt(dt) per sample) and a bias
// random walk (std sigma_rw sqrt(dt) per step) on top of a turn-on bias. Fixed seed.
#pragma once

#include <random>
#include <vector>

#include "core/calibration.h"
#include "core/measurements.h"
#include "core/time.h"

namespace hvio::test {

inline std::vector<ImuSample> addImuNoise(std::vector<ImuSample> samples,
                                          const ImuCalibration& noise, const Vec3& bias_gyro,
                                          const Vec3& bias_accel, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const auto draw = [&](double sigma) {
    return Vec3(sigma * gauss(rng), sigma * gauss(rng), sigma * gauss(rng));
  };
  Vec3 bg = bias_gyro;
  Vec3 ba = bias_accel;
  for (size_t k = 0; k < samples.size(); ++k) {
    const double dt =
        k == 0 ? 1.0 / noise.rate_hz : nsToSeconds(samples[k].t_ns - samples[k - 1].t_ns);
    bg += draw(noise.gyro_random_walk * std::sqrt(dt));
    ba += draw(noise.accel_random_walk * std::sqrt(dt));
    samples[k].w_b_radps += bg + draw(noise.gyro_noise_density / std::sqrt(dt));
    samples[k].a_b_mps2 += ba + draw(noise.accel_noise_density / std::sqrt(dt));
  }
  return samples;
}

}  // namespace hvio::test
