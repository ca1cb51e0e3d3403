// IMU and RTK sensor models: the truth plus the errors of real sensors.
#pragma once

#include <optional>
#include <random>

#include <GeographicLib/LocalCartesian.hpp>

#include "core/calibration.h"
#include "core/measurements.h"
#include "sim/trajectory.h"

namespace hvio::sim {

struct ImuParams {
  // Noise densities (continuous time, Kalibr/EuRoC convention) are those of the chosen model
  // unless set explicitly. consumer_mems: a TDK ICM-20948-class part; adis16448: EuRoC's IMU.
  std::string model = "consumer_mems";
  double rate_hz = 200.0;
  double gyro_noise_density = 2.6e-4;                  // rad / s / sqrt(Hz)
  double gyro_random_walk = 4.0e-5;                    // rad / s^2 / sqrt(Hz)
  double accel_noise_density = 2.2e-3;                 // m / s^2 / sqrt(Hz)
  double accel_random_walk = 1.0e-3;                   // m / s^3 / sqrt(Hz)
  Vec3 gyro_bias0_radps = Vec3(0.004, -0.006, 0.003);  // turn-on bias
  Vec3 accel_bias0_mps2 = Vec3(0.08, -0.06, 0.12);
  bool noise = true;  // false: ideal measurements and constant biases
};

// Sets the four densities of a named model; false for an unknown name.
bool applyImuModel(const std::string& model, ImuParams* params);

class ImuSimulator {
 public:
  // gravity_mps2: the world's gravity (the trajectory's), part of every specific force.
  ImuSimulator(const ImuParams& params, double gravity_mps2, uint64_t seed);

  // Measurement at t_ns of the truth; advances the bias random walk by one sample period.
  ImuSample measure(int64_t t_ns, const TrajectoryPoint& truth);
  const Vec3& gyroBias() const { return bias_gyro_; }
  const Vec3& accelBias() const { return bias_accel_; }

 private:
  Vec3 gaussian3();

  ImuParams params_;
  double gravity_mps2_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Vec3 bias_gyro_;
  Vec3 bias_accel_;
};

// Episodes of one kind (a fix quality other than RTK fixed, or no output at all): they start
// at a constant rate (a Poisson process in the time spent outside such an episode: fixed for the
// quality episodes, writing rows for dropouts) and last an exponentially distributed time, over
// whole rows (ceil(duration / period): the mean is half a period longer). sigma: the per-axis
// position offset each quality episode draws at its start.
struct RtkEpisodeParams {
  double episodes_per_min = 0.0;
  double mean_duration_s = 1.0;
  double sigma_horizontal_m = 0.0;
  double sigma_vertical_m = 0.0;
};

// A consumer dual-band RTK receiver in open sky (u-blox ZED-F9P class; numbers and their
// sources in lib/sim/README.md, RTK): white noise and an error correlated over seconds while
// fixed, float episodes, episodes without corrections (single point), dropouts and latency.
struct RtkParams {
  bool enabled = true;
  double rate_hz = 10.0;
  double origin_latitude_deg = 47.3977;  // world origin (ENU) on the WGS84 ellipsoid
  double origin_longitude_deg = 8.5456;
  double origin_altitude_m = 488.0;
  Vec3 p_b_antenna_m = Vec3(-0.06, 0.0, 0.16);
  double sigma_horizontal_m = 0.01;  // white noise per axis, RTK fixed
  double sigma_vertical_m = 0.02;
  // First-order Gauss-Markov error per axis (stationary sigma, correlation time): a random
  // walk over seconds that does not wander off over an hour, as a fixed solution does not.
  double correlated_sigma_horizontal_m = 0.01;
  double correlated_sigma_vertical_m = 0.015;
  double correlated_time_s = 10.0;
  // Each row is written latency_s after the time its position holds (rtk0/sensor.yaml says so).
  double latency_s = 0.1;
  RtkEpisodeParams float_episodes{0.5, 10.0, 0.2, 0.4};  // fix 5; ambiguities not resolved
  RtkEpisodeParams single_episodes{0.1, 5.0, 1.2, 2.0};  // fix 1; corrections lost, then float
  RtkEpisodeParams dropouts{0.2, 1.0, 0.0, 0.0};         // no rows
  bool noise = true;  // false: an ideal receiver (exact positions, always fixed, no latency)
};

// Magnitude of WGS84 normal gravity (GeographicLib::NormalGravity, centrifugal part included)
// at the world origin: the simulated world's gravity, constant over the few hundred metres
// and tens of metres of height a flight spans (it changes by 3e-6 m/s^2 per metre up).
double originGravityMps2(const RtkParams& origin);

// Called once per RTK period (1 / rate_hz) with the truth at t_ns; returns the row the receiver
// writes for it (its time t_ns + latency), or nothing during a dropout. The white noise has its
// own random stream, so with the other errors off the rows are those of a white-noise receiver.
class RtkSimulator {
 public:
  RtkSimulator(const RtkParams& params, uint64_t seed);

  std::optional<RtkSample> measure(int64_t t_ns, const TrajectoryPoint& truth);
  const GeographicLib::LocalCartesian& localFrame() const { return enu_; }

 private:
  enum class Quality { kFixed, kFloat, kSingle };
  struct Episode {
    double remaining_s = 0.0;
    Vec3 offset_m = Vec3::Zero();
  };

  Vec3 correlatedStep(double weight);
  bool starts(const RtkEpisodeParams& episodes);
  Episode begin(const RtkEpisodeParams& episodes);
  void advanceQuality();

  RtkParams params_;
  double dt_s_;
  GeographicLib::LocalCartesian enu_;
  std::mt19937_64 rng_;          // white noise
  std::mt19937_64 episode_rng_;  // episode starts, durations and offsets
  std::mt19937_64 correlated_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};  // of rng_ only: it caches a draw
  std::normal_distribution<double> episode_normal_{0.0, 1.0};
  std::normal_distribution<double> correlated_normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  Vec3 correlated_m_ = Vec3::Zero();
  Quality quality_ = Quality::kFixed;
  Episode quality_episode_;
  Episode dropout_;
};

}  // namespace hvio::sim
