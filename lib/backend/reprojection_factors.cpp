#include "backend/reprojection_factors.h"

namespace hvio::backend {

namespace {

Vec3 bearing(const Vec2& xy) { return Vec3(xy.x(), xy.y(), 1.0); }

SE3 poseFromBlock(const double* block) {
  return SE3(Eigen::Map<const Quat>(block + 3), Eigen::Map<const Vec3>(block));
}

// Ceres wants the Jacobian w.r.t. the ambient pose block: the tangent one times the manifold's
// MinusJacobian (as imu/imu_factor.cpp does).
void writePoseJacobian(const Mat26& d_r_d_tangent, const Quat& q, double* out) {
  if (!out) return;
  Eigen::Map<Eigen::Matrix<double, 2, imu::kPoseSize, Eigen::RowMajor>> J(out);
  J.leftCols<3>() = d_r_d_tangent.leftCols<3>();
  J.rightCols<4>() = d_r_d_tangent.rightCols<3>() * imu::quatMinusJacobian(q);
}

}  // namespace

Mat23 normalizedProjectionJacobian(const Vec3& p) {
  const double iz = 1.0 / p.z();
  Mat23 J;
  J << iz, 0.0, -p.x() * iz * iz, 0.0, iz, -p.y() * iz * iz;
  return J;
}

StereoAnchorFactor::StereoAnchorFactor(const Vec2& xy_anchor, const Vec2& xy_right,
                                       const SE3& T_c1_c0, double sqrt_info)
    : bearing_c0_(bearing(xy_anchor)),
      xy_right_(xy_right),
      T_c1_c0_(T_c1_c0),
      sqrt_info_(sqrt_info) {}

bool StereoAnchorFactor::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const double rho = parameters[0][0];
  const Vec3 p_c1 = T_c1_c0_ * (bearing_c0_ / rho);
  Eigen::Map<Vec2> r(residuals);
  r = sqrt_info_ * (p_c1.head<2>() / p_c1.z() - xy_right_);
  if (jacobians && jacobians[0]) {
    Eigen::Map<Vec2> J(jacobians[0]);
    J = sqrt_info_ * normalizedProjectionJacobian(p_c1) * T_c1_c0_.rotation() *
        (-bearing_c0_ / (rho * rho));
  }
  return true;
}

TwoFrameFactor::TwoFrameFactor(const Vec2& xy_anchor, const Vec2& xy_j, const SE3& T_b_c0,
                               const SE3& T_b_cj, double sqrt_info)
    : bearing_c0_(bearing(xy_anchor)),
      xy_j_(xy_j),
      T_b_c0_(T_b_c0),
      T_cj_b_(T_b_cj.inverse()),
      sqrt_info_(sqrt_info) {}

Vec2 TwoFrameFactor::residual(const SE3& T_w_bi, const SE3& T_w_bj, double rho, Mat26* d_r_d_i,
                              Mat26* d_r_d_j, Vec2* d_r_d_rho) const {
  const Vec3 p_c0 = bearing_c0_ / rho;
  const Vec3 p_bi = T_b_c0_ * p_c0;
  const Vec3 p_w = T_w_bi * p_bi;
  const Mat3 R_bj_w = T_w_bj.rotation().transpose();
  const Vec3 p_bj = R_bj_w * (p_w - T_w_bj.translation());
  const Vec3 p_cj = T_cj_b_ * p_bj;
  const Vec2 r = sqrt_info_ * (p_cj.head<2>() / p_cj.z() - xy_j_);
  if (!d_r_d_i && !d_r_d_j && !d_r_d_rho) return r;
  const Eigen::Matrix<double, 2, 3> D =
      sqrt_info_ * normalizedProjectionJacobian(p_cj) * T_cj_b_.rotation();
  const Eigen::Matrix<double, 2, 3> D_w = D * R_bj_w;  // d r / d p_w
  const Mat3 R_w_bi = T_w_bi.rotation();
  if (d_r_d_i) {
    d_r_d_i->leftCols<3>() = D_w;
    d_r_d_i->rightCols<3>() = -D_w * R_w_bi * hat(p_bi);
  }
  if (d_r_d_j) {
    d_r_d_j->leftCols<3>() = -D_w;
    d_r_d_j->rightCols<3>() = D * hat(p_bj);
  }
  if (d_r_d_rho) *d_r_d_rho = D_w * R_w_bi * T_b_c0_.rotation() * (-bearing_c0_ / (rho * rho));
  return r;
}

bool TwoFrameFactor::Evaluate(double const* const* parameters, double* residuals,
                              double** jacobians) const {
  const SE3 T_w_bi = poseFromBlock(parameters[0]);
  const SE3 T_w_bj = poseFromBlock(parameters[1]);
  const double rho = parameters[2][0];
  Eigen::Map<Vec2> r(residuals);
  if (!jacobians) {
    r = residual(T_w_bi, T_w_bj, rho);
    return true;
  }
  Mat26 d_i;
  Mat26 d_j;
  Vec2 d_rho;
  r = residual(T_w_bi, T_w_bj, rho, &d_i, &d_j, &d_rho);
  writePoseJacobian(d_i, T_w_bi.quat(), jacobians[0]);
  writePoseJacobian(d_j, T_w_bj.quat(), jacobians[1]);
  if (jacobians[2]) {
    Eigen::Map<Vec2> J_rho(jacobians[2]);
    J_rho = d_rho;
  }
  return true;
}

}  // namespace hvio::backend
