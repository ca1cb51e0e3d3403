#include "sim/sensor_models.h"

#include <cmath>

#include <GeographicLib/NormalGravity.hpp>

#include "core/time.h"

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

namespace {

Vec3 perAxis(double horizontal_m, double vertical_m) {
  return Vec3(horizontal_m, horizontal_m, vertical_m);
}

}  // namespace

RtkSimulator::RtkSimulator(const RtkParams& params, uint64_t seed)
    : params_(params),
      dt_s_(1.0 / params.rate_hz),
      enu_(params.origin_latitude_deg, params.origin_longitude_deg, params.origin_altitude_m),
      rng_(seed ^ 0x7e7e0f0full),
      episode_rng_(seed ^ 0x5e15de5ull),
      correlated_rng_(seed ^ 0xc0441a7edull) {
  correlated_m_ = correlatedStep(1.0);  // the stationary distribution from the start
}

Vec3 RtkSimulator::correlatedStep(double weight) {
  const Vec3 sigma =
      perAxis(params_.correlated_sigma_horizontal_m, params_.correlated_sigma_vertical_m);
  Vec3 step;
  for (int k = 0; k < 3; ++k) step[k] = weight * sigma[k] * correlated_normal_(correlated_rng_);
  return step;
}

bool RtkSimulator::starts(const RtkEpisodeParams& episodes) {
  // A Poisson process: the chance of a start within one period, at any rate.
  return episodes.episodes_per_min > 0.0 &&
         uniform_(episode_rng_) < -std::expm1(-episodes.episodes_per_min / 60.0 * dt_s_);
}

RtkSimulator::Episode RtkSimulator::begin(const RtkEpisodeParams& episodes) {
  Episode e;
  e.remaining_s = -episodes.mean_duration_s * std::log1p(-uniform_(episode_rng_));
  const Vec3 sigma = perAxis(episodes.sigma_horizontal_m, episodes.sigma_vertical_m);
  for (int k = 0; k < 3; ++k) e.offset_m[k] = sigma[k] * episode_normal_(episode_rng_);
  return e;
}

// One RTK period on. An episode covers at least the row it starts on; one without corrections
// is followed by a float one (the receiver resolves its ambiguities again), then fixed.
void RtkSimulator::advanceQuality() {
  if (dropout_.remaining_s > 0.0) {
    dropout_.remaining_s -= dt_s_;
  } else if (starts(params_.dropouts)) {
    dropout_ = begin(params_.dropouts);
  }
  if (quality_ != Quality::kFixed) {
    quality_episode_.remaining_s -= dt_s_;
    if (quality_episode_.remaining_s > 0.0) return;
    if (quality_ == Quality::kSingle) {
      quality_ = Quality::kFloat;
      quality_episode_ = begin(params_.float_episodes);
    } else {
      quality_ = Quality::kFixed;
    }
    return;
  }
  if (starts(params_.single_episodes)) {
    quality_ = Quality::kSingle;
    quality_episode_ = begin(params_.single_episodes);
  } else if (starts(params_.float_episodes)) {
    quality_ = Quality::kFloat;
    quality_episode_ = begin(params_.float_episodes);
  }
}

std::optional<RtkSample> RtkSimulator::measure(int64_t t_ns, const TrajectoryPoint& truth) {
  Vec3 p_w_antenna = truth.p_w_b + truth.q_w_b * params_.p_b_antenna_m;
  RtkSample sample;
  sample.t_ns = t_ns;
  sample.fix = static_cast<int>(RtkFix::kFixed);
  const Vec3 white = perAxis(params_.sigma_horizontal_m, params_.sigma_vertical_m);
  sample.std_enu_m = white;
  if (params_.noise) {
    for (int k = 0; k < 3; ++k) p_w_antenna[k] += white[k] * normal_(rng_);
    const double a = std::exp(-dt_s_ / params_.correlated_time_s);
    correlated_m_ = a * correlated_m_ + correlatedStep(std::sqrt(1.0 - a * a));
    p_w_antenna += correlated_m_;
    advanceQuality();
    Vec3 variance = white.cwiseAbs2() + perAxis(params_.correlated_sigma_horizontal_m,
                                                params_.correlated_sigma_vertical_m)
                                            .cwiseAbs2();
    if (quality_ != Quality::kFixed) {
      const RtkEpisodeParams& e =
          quality_ == Quality::kFloat ? params_.float_episodes : params_.single_episodes;
      p_w_antenna += quality_episode_.offset_m;
      variance += perAxis(e.sigma_horizontal_m, e.sigma_vertical_m).cwiseAbs2();
      sample.fix = static_cast<int>(quality_ == Quality::kFloat ? RtkFix::kFloat : RtkFix::kSingle);
    }
    sample.std_enu_m = variance.cwiseSqrt();
    sample.t_ns = t_ns + secondsToNs(params_.latency_s);
    if (dropout_.remaining_s > 0.0) return std::nullopt;
  }
  enu_.Reverse(p_w_antenna.x(), p_w_antenna.y(), p_w_antenna.z(), sample.latitude_deg,
               sample.longitude_deg, sample.altitude_m);
  return sample;
}

}  // namespace hvio::sim
