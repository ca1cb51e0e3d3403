#include "imu/static_alignment.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/statistics.h"
#include "core/time.h"

namespace hvio::imu {

double gyroBiasSigmaRadps(const StaticAlignment& alignment, double gyro_random_walk, int64_t t_ns) {
  const double mean_variance = alignment.gyro_std_radps * alignment.gyro_std_radps / 3.0 /
                               static_cast<double>(std::max<size_t>(alignment.num_samples, 1));
  // The random walk from the rest's mean: T / 3 over the rest of duration T, then the time since.
  const double rest_s = nsToSeconds(alignment.t_end_ns - alignment.state.t_ns);
  const double t_s = rest_s / 3.0 + std::max(0.0, nsToSeconds(t_ns - alignment.t_end_ns));
  return std::sqrt(mean_variance + gyro_random_walk * gyro_random_walk * t_s);
}

Vec3 deadReckoningVelocitySigmaMps(const StaticAlignment& alignment, const ImuCalibration& noise,
                                   double gravity_mps2, int64_t t_ns) {
  const double n = static_cast<double>(std::max<size_t>(alignment.num_samples, 1));
  const double gyro_mean_var = alignment.gyro_std_radps * alignment.gyro_std_radps / 3.0 / n;
  const double accel_mean_var = alignment.accel_std_mps2 * alignment.accel_std_mps2 / 3.0 / n;
  const double t = std::max(0.0, nsToSeconds(t_ns - alignment.t_end_ns));
  const double rest_s = nsToSeconds(alignment.t_end_ns - alignment.state.t_ns);
  const double g2 = gravity_mps2 * gravity_mps2;
  const double an2 = noise.accel_noise_density * noise.accel_noise_density;
  const double aw2 = noise.accel_random_walk * noise.accel_random_walk;
  const double gn2 = noise.gyro_noise_density * noise.gyro_noise_density;
  const double gw2 = noise.gyro_random_walk * noise.gyro_random_walk;
  // A bias random walk leaves the bias at the rest's end off the rest's mean by a variance of
  // rw^2 T / 3 (T the rest's duration): a constant bias error from then on, like the means'.
  const double accel_bias_var = accel_mean_var + aw2 * rest_s / 3.0;
  const double gyro_bias_var = gyro_mean_var + gw2 * rest_s / 3.0;
  // Every axis: white specific force (an^2 t), its bias random walk (aw^2 t^3 / 3) and the
  // constant specific-force error (as tilt or vertical bias) times t.
  const double common = an2 * t + aw2 * t * t * t / 3.0 + accel_bias_var * t * t;
  // Horizontal: gravity tilted by the integrated rate error, a constant bias (g b t^2 / 2), the
  // white rate (a tilt random walk, g^2 gn^2 t^3 / 3) and its bias random walk (g^2 gw^2 t^5 /
  // 20).
  const double tilt = g2 * (gyro_bias_var * std::pow(t, 4) / 4.0 + gn2 * std::pow(t, 3) / 3.0 +
                            gw2 * std::pow(t, 5) / 20.0);
  return Vec3(std::sqrt(common + tilt), std::sqrt(common + tilt), std::sqrt(common));
}

bool StaticAligner::add(const ImuSample& sample) {
  samples_.push_back(sample);
  return ready();
}

bool StaticAligner::ready() const {
  return !samples_.empty() &&
         nsToSeconds(samples_.back().t_ns - samples_.front().t_ns) >= params_.static_duration_s;
}

StaticAlignment StaticAligner::align() const {
  if (samples_.empty()) throw std::logic_error("StaticAligner::align: no IMU samples");
  std::vector<Vec3> gyro;
  std::vector<Vec3> accel;
  Vec3 gyro_mean = Vec3::Zero();
  Vec3 accel_mean = Vec3::Zero();
  for (const ImuSample& s : samples_) {
    gyro.push_back(s.w_b_radps);
    accel.push_back(s.a_b_mps2);
    gyro_mean += s.w_b_radps;
    accel_mean += s.a_b_mps2;
  }
  const double n = static_cast<double>(samples_.size());
  gyro_mean /= n;
  accel_mean /= n;

  StaticAlignment out;
  out.num_samples = samples_.size();
  out.gyro_std_radps = rmsDeviation(gyro);
  out.accel_std_mps2 = rmsDeviation(accel);
  out.at_rest = out.gyro_std_radps <= params_.static_max_gyro_std_radps &&
                out.accel_std_mps2 <= params_.static_max_accel_std_mps2;

  // At rest the specific force is the reaction to gravity: R_w_b * f_b = (0, 0, g).
  const Quat q_tilt = Quat::FromTwoVectors(accel_mean, Vec3::UnitZ());
  const Mat3 R_tilt = q_tilt.toRotationMatrix();
  const double yaw = std::atan2(R_tilt(1, 0), R_tilt(0, 0));
  const Quat q_w_b = (Eigen::AngleAxisd(-yaw, Vec3::UnitZ()) * q_tilt).normalized();

  out.state.t_ns = samples_.front().t_ns;
  out.t_end_ns = samples_.back().t_ns;
  out.state.q_w_b = q_w_b;
  out.state.bias_gyro_radps = gyro_mean;
  // Only the accelerometer bias along gravity is observable at rest (the rest is absorbed in the
  // tilt): its magnitude error.
  out.state.bias_accel_mps2 = accel_mean - q_w_b.conjugate() * Vec3(0, 0, params_.gravity_mps2);
  return out;
}

}  // namespace hvio::imu
