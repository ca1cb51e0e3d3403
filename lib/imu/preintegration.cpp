#include "imu/preintegration.h"

#include <stdexcept>

#include "core/lie.h"
#include "core/time.h"

namespace hvio::imu {

namespace {

// Noise of one step: [n_a, n_g, n_bg, n_ba]. The white noises are the continuous noise averaged
// over the step (one per step, entering both mid-point halves): per-sample noises would be
// shared by two consecutive steps, which VINS-Mono's independent n_0/n_1 model counts as
// independent and so underestimates the covariance by about a factor two.
using Mat15x12 = Eigen::Matrix<double, 15, 12>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

}  // namespace

Preintegration::Preintegration(const ImuSample& start, const ImuBias& bias,
                               const ImuCalibration& noise)
    : noise_(noise), bias_(bias), samples_{start} {}

void Preintegration::reset() {
  dt_s_ = 0.0;
  delta_q_ = Quat::Identity();
  delta_v_.setZero();
  delta_p_.setZero();
  jacobian_.setIdentity();
  covariance_.setZero();
  sqrt_information_.setZero();
}

void Preintegration::add(const ImuSample& sample) {
  if (sample.t_ns <= samples_.back().t_ns) {
    throw std::invalid_argument("Preintegration::add: IMU samples must be in increasing time");
  }
  integrateStep(samples_.back(), sample);
  samples_.push_back(sample);
  updateSqrtInformation();
}

void Preintegration::updateSqrtInformation() {
  sqrt_information_ = Eigen::LLT<Mat15>(covariance_.inverse()).matrixU();
}

void Preintegration::repropagate(const ImuBias& bias) {
  bias_ = bias;
  reset();
  for (size_t k = 1; k < samples_.size(); ++k) integrateStep(samples_[k - 1], samples_[k]);
  if (samples_.size() > 1) updateSqrtInformation();
}

void Preintegration::integrateStep(const ImuSample& s0, const ImuSample& s1) {
  const double dt = nsToSeconds(s1.t_ns - s0.t_ns);
  const Vec3 a0 = s0.a_b_mps2 - bias_.accel_mps2;
  const Vec3 a1 = s1.a_b_mps2 - bias_.accel_mps2;
  const Vec3 w = 0.5 * (s0.w_b_radps + s1.w_b_radps) - bias_.gyro_radps;
  const Vec3 phi = w * dt;

  const Mat3 R0 = delta_q_.toRotationMatrix();
  const Quat q1 = (delta_q_ * expQuat(phi)).normalized();
  const Mat3 R1 = q1.toRotationMatrix();
  const Vec3 acc = 0.5 * (R0 * a0 + R1 * a1);

  // Linearization of the step (right perturbation delta_q * Exp(dtheta)).
  const Mat3 I = Mat3::Identity();
  const Mat3 A = expSO3(phi).transpose();  // d theta_1 / d theta_0
  const Mat3 Jr_dt = rightJacobianSO3(phi) * dt;
  // d acc / d theta_0, through both R0 and R1.
  const Mat3 d_acc_d_theta = -0.5 * (R0 * hat(a0) + R1 * hat(a1) * A);
  const Mat3 d_acc_d_w = -0.5 * R1 * hat(a1) * Jr_dt;  // d acc / d (mean rate)
  const Mat3 d_acc_d_ba = -0.5 * (R0 + R1);

  Mat15 F = Mat15::Identity();
  F.block<3, 3>(kP, kR) = 0.5 * dt * dt * d_acc_d_theta;
  F.block<3, 3>(kP, kV) = I * dt;
  F.block<3, 3>(kP, kBg) = -0.5 * dt * dt * d_acc_d_w;
  F.block<3, 3>(kP, kBa) = 0.5 * dt * dt * d_acc_d_ba;
  F.block<3, 3>(kR, kR) = A;
  F.block<3, 3>(kR, kBg) = -Jr_dt;
  F.block<3, 3>(kV, kR) = dt * d_acc_d_theta;
  F.block<3, 3>(kV, kBg) = -dt * d_acc_d_w;
  F.block<3, 3>(kV, kBa) = dt * d_acc_d_ba;

  Mat15x12 G = Mat15x12::Zero();
  G.block<3, 3>(kP, 0) = -0.5 * dt * dt * d_acc_d_ba;
  G.block<3, 3>(kP, 3) = 0.5 * dt * dt * d_acc_d_w;
  G.block<3, 3>(kR, 3) = Jr_dt;
  G.block<3, 3>(kV, 0) = -dt * d_acc_d_ba;
  G.block<3, 3>(kV, 3) = dt * d_acc_d_w;
  G.block<3, 3>(kBg, 6) = I;
  G.block<3, 3>(kBa, 9) = I;

  // Continuous densities discretized over dt: white noise sigma^2 / dt, random walk sigma^2 dt.
  Mat12 Q = Mat12::Zero();
  Q.block<3, 3>(0, 0) = noise_.accel_noise_density * noise_.accel_noise_density / dt * I;
  Q.block<3, 3>(3, 3) = noise_.gyro_noise_density * noise_.gyro_noise_density / dt * I;
  Q.block<3, 3>(6, 6) = noise_.gyro_random_walk * noise_.gyro_random_walk * dt * I;
  Q.block<3, 3>(9, 9) = noise_.accel_random_walk * noise_.accel_random_walk * dt * I;

  delta_p_ += delta_v_ * dt + 0.5 * acc * dt * dt;
  delta_v_ += acc * dt;
  delta_q_ = q1;
  dt_s_ += dt;
  jacobian_ = F * jacobian_;
  covariance_ = F * covariance_ * F.transpose() + G * Q * G.transpose();
}

PreintegratedDeltas Preintegration::corrected(const ImuBias& bias) const {
  const Vec3 dbg = bias.gyro_radps - bias_.gyro_radps;
  const Vec3 dba = bias.accel_mps2 - bias_.accel_mps2;
  PreintegratedDeltas out;
  out.q_i_j = (delta_q_ * expQuat(jacobian_.block<3, 3>(kR, kBg) * dbg)).normalized();
  out.v_i_j =
      delta_v_ + jacobian_.block<3, 3>(kV, kBg) * dbg + jacobian_.block<3, 3>(kV, kBa) * dba;
  out.p_i_j =
      delta_p_ + jacobian_.block<3, 3>(kP, kBg) * dbg + jacobian_.block<3, 3>(kP, kBa) * dba;
  return out;
}

bool needsRepropagation(const Preintegration& preintegration, const ImuBias& bias,
                        const ImuParams& params) {
  const ImuBias& b0 = preintegration.linearizationBias();
  return (bias.gyro_radps - b0.gyro_radps).norm() > params.repropagate_gyro_bias_radps ||
         (bias.accel_mps2 - b0.accel_mps2).norm() > params.repropagate_accel_bias_mps2;
}

NavState predictState(const NavState& start, const Preintegration& preintegration,
                      const Vec3& g_w) {
  const PreintegratedDeltas d =
      preintegration.corrected({start.bias_gyro_radps, start.bias_accel_mps2});
  const double dt = preintegration.dtSeconds();
  NavState end = start;
  end.t_ns = preintegration.tEndNs();
  end.p_w_b = start.p_w_b + start.v_w_b * dt + 0.5 * g_w * dt * dt + start.q_w_b * d.p_i_j;
  end.v_w_b = start.v_w_b + g_w * dt + start.q_w_b * d.v_i_j;
  end.q_w_b = (start.q_w_b * d.q_i_j).normalized();
  return end;
}

}  // namespace hvio::imu
