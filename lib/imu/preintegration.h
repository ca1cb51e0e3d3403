// IMU pre-integration between two keyframes i and j (Forster et al. 2017, VINS-Mono): the
// mid-point rule over consecutive samples, the first-order bias Jacobians and the covariance of
// the deltas from the sensor noise densities. Deltas are expressed in body frame b_i and do not
// contain gravity. Error-state order everywhere: [p, theta, v, bias_gyro, bias_accel].
#pragma once

#include <cstdint>
#include <vector>

#include "core/calibration.h"
#include "core/measurements.h"
#include "core/types.h"
#include "imu/imu_params.h"

namespace hvio::imu {

// Offsets of the blocks of a 15-dimensional IMU error state / residual.
inline constexpr int kP = 0;
inline constexpr int kR = 3;
inline constexpr int kV = 6;
inline constexpr int kBg = 9;
inline constexpr int kBa = 12;

// Biases at which the deltas are linearized.
struct ImuBias {
  Vec3 gyro_radps = Vec3::Zero();
  Vec3 accel_mps2 = Vec3::Zero();
};

// Delta rotation, velocity and position corrected to a bias (first order, Forster eq. 44).
struct PreintegratedDeltas {
  Quat q_i_j = Quat::Identity();
  Vec3 v_i_j = Vec3::Zero();
  Vec3 p_i_j = Vec3::Zero();
};

class Preintegration {
 public:
  // Starts at sample `start` (time t_i) with the linearization bias.
  Preintegration(const ImuSample& start, const ImuBias& bias, const ImuCalibration& noise);

  // Integrates from the last sample to `sample` by the mid-point rule.
  void add(const ImuSample& sample);
  // Re-integrates all samples with a new linearization bias (when the bias moved far).
  void repropagate(const ImuBias& bias);

  int64_t tStartNs() const { return samples_.front().t_ns; }
  int64_t tEndNs() const { return samples_.back().t_ns; }
  double dtSeconds() const { return dt_s_; }
  const ImuBias& linearizationBias() const { return bias_; }

  // Deltas at the linearization bias.
  const Quat& deltaQ() const { return delta_q_; }
  const Vec3& deltaV() const { return delta_v_; }
  const Vec3& deltaP() const { return delta_p_; }
  // d(delta error state at j) / d(error state at i) accumulated over the interval; its bias
  // columns are the bias Jacobians.
  const Mat15& jacobian() const { return jacobian_; }
  const Mat15& covariance() const { return covariance_; }
  // Upper-triangular U with U^T U = covariance^-1, for whitening residuals; updated with the
  // covariance (zero before the first add()).
  const Mat15& sqrtInformation() const { return sqrt_information_; }

  // Deltas corrected to `bias` to first order.
  PreintegratedDeltas corrected(const ImuBias& bias) const;

 private:
  void integrateStep(const ImuSample& s0, const ImuSample& s1);
  void updateSqrtInformation();
  void reset();

  ImuCalibration noise_;
  ImuBias bias_;
  std::vector<ImuSample> samples_;
  double dt_s_ = 0.0;
  Quat delta_q_ = Quat::Identity();
  Vec3 delta_v_ = Vec3::Zero();
  Vec3 delta_p_ = Vec3::Zero();
  Mat15 jacobian_ = Mat15::Identity();
  Mat15 covariance_ = Mat15::Zero();
  Mat15 sqrt_information_ = Mat15::Zero();
};

// True once `bias` is farther from the linearization bias than the params' thresholds, i.e. the
// first-order correction is no longer trusted and repropagate(bias) is due.
bool needsRepropagation(const Preintegration& preintegration, const ImuBias& bias,
                        const ImuParams& params);

// The state at preintegration.tEndNs() from `start` at its start, with the deltas corrected to
// start's biases (Forster 2017 eq. 33); the biases are carried over. g_w: world gravity.
NavState predictState(const NavState& start, const Preintegration& preintegration, const Vec3& g_w);

}  // namespace hvio::imu
