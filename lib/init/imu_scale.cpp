#include "init/imu_scale.h"

#include <Eigen/QR>

#include <cmath>

namespace hvio::init {

std::optional<ImuScale> alignScaleWithImu(const std::vector<Vec3>& p_c0_ck_unit,
                                          const std::vector<Quat>& q_w_b, const Vec3& t_b_c,
                                          const std::vector<WindowFrame>& window,
                                          const imu::ImuBias& bias, const Vec3& g_w) {
  const int n = static_cast<int>(window.size());
  const int unknowns = 1 + 3 * n;  // [s, v_0, ..., v_{n-1}]
  const int rows = 6 * (n - 1);
  if (rows <= unknowns) return std::nullopt;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, unknowns);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(rows);
  for (int j = 1; j < n; ++j) {
    const int i = j - 1;
    const int r = 6 * i;
    const imu::Preintegration& p = *window[j].imu_from_previous;
    const imu::PreintegratedDeltas delta = p.corrected(bias);
    const double dt = p.dtSeconds();
    const Mat3 R_w_bi = q_w_b[i].toRotationMatrix();
    const Mat3 R_w_bj = q_w_b[j].toRotationMatrix();
    A.block<3, 1>(r, 0) = p_c0_ck_unit[j] - p_c0_ck_unit[i];
    A.block<3, 3>(r, 1 + 3 * i) = -dt * Mat3::Identity();
    b.segment<3>(r) = 0.5 * dt * dt * g_w + R_w_bi * delta.p_i_j + (R_w_bj - R_w_bi) * t_b_c;
    A.block<3, 3>(r + 3, 1 + 3 * i) = -Mat3::Identity();
    A.block<3, 3>(r + 3, 1 + 3 * j) = Mat3::Identity();
    b.segment<3>(r + 3) = dt * g_w + R_w_bi * delta.v_i_j;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < unknowns) return std::nullopt;
  const Eigen::VectorXd x = qr.solve(b);
  if (!(std::isfinite(x(0)) && x(0) > 0.0)) return std::nullopt;
  // Var(s) = sigma^2 [(A^T A)^-1]_00, with sigma^2 the residuals' variance.
  const double sigma2 = (A * x - b).squaredNorm() / static_cast<double>(rows - unknowns);
  const Eigen::MatrixXd AtA_inv = (A.transpose() * A).inverse();
  return ImuScale{x(0), std::sqrt(sigma2 * AtA_inv(0, 0))};
}

}  // namespace hvio::init
