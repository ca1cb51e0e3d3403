#include "init/gyro_bias.h"

#include "core/lie.h"

namespace hvio::init {

Vec3 solveGyroBias(const std::vector<Quat>& q_w_b, const std::vector<WindowFrame>& window,
                   const std::optional<GyroBiasPrior>& prior) {
  const Vec3 bias_prior = window.front().state.bias_gyro_radps;
  const double rotation_information =
      prior ? 1.0 / (prior->rotation_sigma_rad * prior->rotation_sigma_rad) : 1.0;
  Vec3 bias_gyro = bias_prior;
  // The residual log(dR(b)^-1 R_i^T R_j) is linear in b to first order (Forster eq. 44): one
  // Gauss-Newton step solves it, a second removes what the first-order correction misses.
  for (int iteration = 0; iteration < 2; ++iteration) {
    Mat3 A = Mat3::Zero();
    Vec3 b = Vec3::Zero();
    for (size_t k = 1; k < window.size(); ++k) {
      const imu::Preintegration& p = *window[k].imu_from_previous;
      imu::ImuBias bias = p.linearizationBias();
      bias.gyro_radps = bias_gyro;
      const Quat q_bi_bj = q_w_b[k - 1].conjugate() * q_w_b[k];
      const Vec3 r = logQuat(p.corrected(bias).q_i_j.conjugate() * q_bi_bj);
      const Mat3 J = p.jacobian().block<3, 3>(imu::kR, imu::kBg);
      A += rotation_information * J.transpose() * J;
      b += rotation_information * J.transpose() * r;
    }
    if (prior) {
      const double bias_information = 1.0 / (prior->bias_sigma_radps * prior->bias_sigma_radps);
      A += bias_information * Mat3::Identity();
      b -= bias_information * (bias_gyro - bias_prior);
    }
    bias_gyro += A.ldlt().solve(b);
  }
  return bias_gyro;
}

}  // namespace hvio::init
