#include "sim/sensor_models.h"

#include <cmath>

#include <GeographicLib/NormalGravity.hpp>

namespace hvio::sim {

bool applyImuModel(const std::string& model, ImuParams* params) {
  if (model == "consumer_mems") {
    params->gyro_noise_density = 2.6e-4;
    params->gyro_random_walk = 4.0e-5;
    params->accel_noise_density = 2.2e-3;
    params->accel_random_walk = 1.0e-3;
  } else if (model == "adis16448") {
    params->gyro_noise_density = 1.6968e-4;
    params->gyro_random_walk = 1.9393e-5;
    params->accel_noise_density = 2.0e-3;
    params->accel_random_walk = 3.0e-3;
  } else {
    return false;
  }
  params->model = model;
  return true;
}

ImuSimulator::ImuSimulator(const ImuParams& params, double gravity_mps2, uint64_t seed)
    : params_(params),
      gravity_mps2_(gravity_mps2),
      rng_(seed ^ 0x1a2b3c4d5e6full),
      bias_gyro_(params.gyro_bias0_radps),
      bias_accel_(params.accel_bias0_mps2) {}

Vec3 ImuSimulator::gaussian3() {
  const double x = normal_(rng_), y = normal_(rng_), z = normal_(rng_);
  return Vec3(x, y, z);
}

ImuSample ImuSimulator::measure(int64_t t_ns, const TrajectoryPoint& truth) {
  ImuSample sample;
  sample.t_ns = t_ns;
  sample.w_b_radps = truth.w_b_radps + bias_gyro_;
  sample.a_b_mps2 = truth.specificForce(gravity_mps2_) + bias_accel_;
  if (!params_.noise) return sample;
  // Discrete white noise of a density sampled at rate_hz: sigma_d = density * sqrt(rate);
  // the random walk over one period: sigma = density * sqrt(dt).
  const double sqrt_rate = std::sqrt(params_.rate_hz);
  sample.w_b_radps += params_.gyro_noise_density * sqrt_rate * gaussian3();
  sample.a_b_mps2 += params_.accel_noise_density * sqrt_rate * gaussian3();
  bias_gyro_ += params_.gyro_random_walk / sqrt_rate * gaussian3();
  bias_accel_ += params_.accel_random_walk / sqrt_rate * gaussian3();
  return sample;
}

double originGravityMps2(const RtkParams& origin) {
  double gamma_north = 0.0, gamma_up = 0.0;
  GeographicLib::NormalGravity::WGS84().Gravity(origin.origin_latitude_deg,
                                                origin.origin_altitude_m, gamma_north, gamma_up);
  return std::hypot(gamma_north, gamma_up);
}

RtkSimulator::RtkSimulator(const RtkParams& params, uint64_t seed)
    : params_(params),
      enu_(params.origin_latitude_deg, params.origin_longitude_deg, params.origin_altitude_m),
      rng_(seed ^ 0x7e7e0f0full) {}

RtkSample RtkSimulator::measure(int64_t t_ns, const TrajectoryPoint& truth) {
  Vec3 p_w_antenna = truth.p_w_b + truth.q_w_b * params_.p_b_antenna_m;
  const Vec3 sigma(params_.sigma_horizontal_m, params_.sigma_horizontal_m,
                   params_.sigma_vertical_m);
  if (params_.noise) {
    for (int k = 0; k < 3; ++k) p_w_antenna[k] += sigma[k] * normal_(rng_);
  }
  RtkSample sample;
  sample.t_ns = t_ns;
  enu_.Reverse(p_w_antenna.x(), p_w_antenna.y(), p_w_antenna.z(), sample.latitude_deg,
               sample.longitude_deg, sample.altitude_m);
  sample.fix = static_cast<int>(RtkFix::kFixed);
  sample.std_enu_m = sigma;
  return sample;
}

}  // namespace hvio::sim
