// IMU and RTK sensor models: the truth plus the errors of real sensors.
#pragma once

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

struct RtkParams {
  bool enabled = true;
  double rate_hz = 10.0;
  double origin_latitude_deg = 47.3977;  // world origin (ENU) on the WGS84 ellipsoid
  double origin_longitude_deg = 8.5456;
  double origin_altitude_m = 488.0;
  Vec3 p_b_antenna_m = Vec3(-0.06, 0.0, 0.16);
  double sigma_horizontal_m = 0.01;  // per axis, RTK fixed
  double sigma_vertical_m = 0.02;
  bool noise = true;
};

// Magnitude of WGS84 normal gravity (GeographicLib::NormalGravity, centrifugal part included)
// at the world origin: the simulated world's gravity, constant over the few hundred metres
// and tens of metres of height a flight spans (it changes by 3e-6 m/s^2 per metre up).
double originGravityMps2(const RtkParams& origin);

class RtkSimulator {
 public:
  RtkSimulator(const RtkParams& params, uint64_t seed);

  RtkSample measure(int64_t t_ns, const TrajectoryPoint& truth);
  const GeographicLib::LocalCartesian& localFrame() const { return enu_; }

 private:
  RtkParams params_;
  GeographicLib::LocalCartesian enu_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace hvio::sim
