#include "imu/imu_factor.h"

#include "core/lie.h"

namespace hvio::imu {

Vec15 imuResidual(const Preintegration& preintegration, const Vec3& g_w, const KeyframeState& i,
                  const KeyframeState& j, Mat15* d_r_d_i, Mat15* d_r_d_j) {
  const double T = preintegration.dtSeconds();
  const Mat15& J = preintegration.jacobian();
  const ImuBias& bias0 = preintegration.linearizationBias();
  const Vec3 dbg = i.bias.gyro_radps - bias0.gyro_radps;
  const PreintegratedDeltas d = preintegration.corrected(i.bias);

  const Mat3 R_i_w = i.q_w_b.toRotationMatrix().transpose();
  const Vec3 p_term = j.p_w_b - i.p_w_b - i.v_w_b * T - 0.5 * g_w * T * T;
  const Vec3 v_term = j.v_w_b - i.v_w_b - g_w * T;
  const Quat E = d.q_i_j.conjugate() * i.q_w_b.conjugate() * j.q_w_b;

  Vec15 r;
  r.segment<3>(kP) = R_i_w * p_term - d.p_i_j;
  r.segment<3>(kR) = logQuat(E);
  r.segment<3>(kV) = R_i_w * v_term - d.v_i_j;
  r.segment<3>(kBg) = j.bias.gyro_radps - i.bias.gyro_radps;
  r.segment<3>(kBa) = j.bias.accel_mps2 - i.bias.accel_mps2;

  const Mat3 Jr_inv = rightJacobianInvSO3(r.segment<3>(kR));
  const Mat3 E_T = E.toRotationMatrix().transpose();
  if (d_r_d_i) {
    Mat15& A = *d_r_d_i;
    A.setZero();
    A.block<3, 3>(kP, kP) = -R_i_w;
    A.block<3, 3>(kP, kR) = hat(R_i_w * p_term);
    A.block<3, 3>(kP, kV) = -R_i_w * T;
    A.block<3, 3>(kP, kBg) = -J.block<3, 3>(kP, kBg);
    A.block<3, 3>(kP, kBa) = -J.block<3, 3>(kP, kBa);
    A.block<3, 3>(kR, kR) = -Jr_inv * (j.q_w_b.conjugate() * i.q_w_b).toRotationMatrix();
    const Mat3 J_r_bg = J.block<3, 3>(kR, kBg);
    A.block<3, 3>(kR, kBg) = -Jr_inv * E_T * rightJacobianSO3(J_r_bg * dbg) * J_r_bg;
    A.block<3, 3>(kV, kR) = hat(R_i_w * v_term);
    A.block<3, 3>(kV, kV) = -R_i_w;
    A.block<3, 3>(kV, kBg) = -J.block<3, 3>(kV, kBg);
    A.block<3, 3>(kV, kBa) = -J.block<3, 3>(kV, kBa);
    A.block<3, 3>(kBg, kBg) = -Mat3::Identity();
    A.block<3, 3>(kBa, kBa) = -Mat3::Identity();
  }
  if (d_r_d_j) {
    Mat15& B = *d_r_d_j;
    B.setZero();
    B.block<3, 3>(kP, kP) = R_i_w;
    B.block<3, 3>(kR, kR) = Jr_inv;
    B.block<3, 3>(kV, kV) = R_i_w;
    B.block<3, 3>(kBg, kBg) = Mat3::Identity();
    B.block<3, 3>(kBa, kBa) = Mat3::Identity();
  }
  return r;
}

ImuFactor::ImuFactor(const Preintegration* preintegration, const Vec3& g_w)
    : preintegration_(preintegration), g_w_(g_w) {}

namespace {

KeyframeState stateFromBlocks(const double* pose, const double* speed_bias) {
  KeyframeState s;
  s.p_w_b = Eigen::Map<const Vec3>(pose);
  s.q_w_b = Eigen::Map<const Quat>(pose + 3).normalized();
  s.v_w_b = Eigen::Map<const Vec3>(speed_bias);
  s.bias.gyro_radps = Eigen::Map<const Vec3>(speed_bias + 3);
  s.bias.accel_mps2 = Eigen::Map<const Vec3>(speed_bias + 6);
  return s;
}

// Ceres wants Jacobians w.r.t. the ambient blocks; d r / d tangent times the manifold's
// MinusJacobian gives one whose product with PlusJacobian (what Ceres uses) is d r / d tangent.
void writeBlockJacobians(const Mat15& d_r_d_tangent, const Mat15& sqrt_info, const Quat& q,
                         double* d_pose, double* d_speed_bias) {
  const Mat15 W = sqrt_info * d_r_d_tangent;
  if (d_pose) {
    Eigen::Map<Eigen::Matrix<double, 15, kPoseSize, Eigen::RowMajor>> Jp(d_pose);
    Jp.leftCols<3>() = W.middleCols<3>(kP);
    Jp.rightCols<4>() = W.middleCols<3>(kR) * quatMinusJacobian(q);
  }
  if (d_speed_bias) {
    Eigen::Map<Eigen::Matrix<double, 15, kSpeedBiasSize, Eigen::RowMajor>> Js(d_speed_bias);
    Js = W.rightCols<9>();
  }
}

}  // namespace

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  const KeyframeState i = stateFromBlocks(parameters[0], parameters[1]);
  const KeyframeState j = stateFromBlocks(parameters[2], parameters[3]);
  Mat15 d_r_d_i;
  Mat15 d_r_d_j;
  const bool want = jacobians != nullptr;
  const Vec15 r = imuResidual(*preintegration_, g_w_, i, j, want ? &d_r_d_i : nullptr,
                              want ? &d_r_d_j : nullptr);
  const Mat15& sqrt_info = preintegration_->sqrtInformation();
  Eigen::Map<Vec15> whitened(residuals);
  whitened = sqrt_info * r;
  if (want) {
    writeBlockJacobians(d_r_d_i, sqrt_info, i.q_w_b, jacobians[0], jacobians[1]);
    writeBlockJacobians(d_r_d_j, sqrt_info, j.q_w_b, jacobians[2], jacobians[3]);
  }
  return true;
}

}  // namespace hvio::imu
