// Analytic Jacobians of the reprojection factors and of the marginalization prior against
// central differences over the tangent spaces (right perturbation of the rotations).
#include <gtest/gtest.h>

#include <ceres/manifold.h>

#include "backend/marginalization.h"
#include "backend/reprojection_factors.h"
#include "core/lie.h"
#include "imu/pose_manifold.h"
#include "test_utils.h"

namespace hvio::backend {
namespace {

// Relative agreement of analytic and central-difference Jacobians: the difference step 1e-6 on
// smooth functions of unit scale leaves ~1e-9 truncation and ~1e-10 round-off error; 1e-6
// relative catches any wrong sign, term or frame while tolerating both.
constexpr double kTol = 1e-6;

void expectNear(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric) {
  ASSERT_EQ(analytic.rows(), numeric.rows());
  ASSERT_EQ(analytic.cols(), numeric.cols());
  EXPECT_LT((analytic - numeric).norm(), kTol * std::max(1.0, numeric.norm()))
      << "analytic\n"
      << analytic << "\nnumeric\n"
      << numeric;
}

SE3 plus(const SE3& T, const Vec6& d) {
  return SE3(T.quat() * expQuat(d.tail<3>()), T.translation() + d.head<3>());
}

// A downward camera 8 cm below the body with a small tilt, the right one 12 cm to the side.
SE3 leftCamera() {
  return SE3(Quat(Eigen::AngleAxisd(EIGEN_PI, Vec3::UnitX())) * expQuat(Vec3(0.01, -0.02, 0.03)),
             Vec3(0.02, 0.01, -0.08));
}
SE3 rightCamera() {
  return leftCamera() * SE3(expQuat(Vec3(0.002, 0.004, -0.003)), Vec3(0.12, 0.001, 0.0));
}

void toBlock(const SE3& T, double* block) {
  Eigen::Map<Vec3>(block + 0) = T.translation();
  Eigen::Map<Quat>(block + 3) = T.quat();
}

struct TwoFrameCase {
  SE3 T_w_bi = SE3(expQuat(Vec3(0.1, -0.05, 0.4)), Vec3(1.0, 2.0, 3.0));
  SE3 T_w_bj = SE3(expQuat(Vec3(0.08, -0.02, 0.5)), Vec3(1.3, 1.9, 3.4));
  double rho = 1.0 / 3.2;
  Vec2 xy_anchor = Vec2(0.1, -0.07);
  Vec2 xy_j = Vec2(0.13, -0.02);
};

void checkTwoFrame(const SE3& T_b_cj) {
  const TwoFrameCase c;
  const TwoFrameFactor factor(c.xy_anchor, c.xy_j, leftCamera(), T_b_cj, 450.0 / 1.5);
  Mat26 d_i;
  Mat26 d_j;
  Vec2 d_rho;
  factor.residual(c.T_w_bi, c.T_w_bj, c.rho, &d_i, &d_j, &d_rho);
  expectNear(d_i,
             test::numericJacobian(
                 [&](const Vec6& d) { return factor.residual(plus(c.T_w_bi, d), c.T_w_bj, c.rho); },
                 Vec6::Zero().eval()));
  expectNear(d_j,
             test::numericJacobian(
                 [&](const Vec6& d) { return factor.residual(c.T_w_bi, plus(c.T_w_bj, d), c.rho); },
                 Vec6::Zero().eval()));
  expectNear(d_rho, test::numericJacobian(
                        [&](const Eigen::Matrix<double, 1, 1>& r) {
                          return factor.residual(c.T_w_bi, c.T_w_bj, r[0]);
                        },
                        Eigen::Matrix<double, 1, 1>(c.rho)));

  // Evaluate's ambient Jacobians times the manifold's PlusJacobian are the tangent ones.
  double pose_i[7];
  double pose_j[7];
  toBlock(c.T_w_bi, pose_i);
  toBlock(c.T_w_bj, pose_j);
  double rho = c.rho;
  const double* params[] = {pose_i, pose_j, &rho};
  Eigen::Matrix<double, 2, 7, Eigen::RowMajor> A_i;
  Eigen::Matrix<double, 2, 7, Eigen::RowMajor> A_j;
  Vec2 A_rho;
  double* jacobians[] = {A_i.data(), A_j.data(), A_rho.data()};
  Vec2 r;
  ASSERT_TRUE(factor.Evaluate(params, r.data(), jacobians));
  EXPECT_LT((r - factor.residual(c.T_w_bi, c.T_w_bj, c.rho)).norm(), 1e-12);
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> P;
  imu::PoseManifold().PlusJacobian(pose_i, P.data());
  expectNear(A_i * P, d_i);
  imu::PoseManifold().PlusJacobian(pose_j, P.data());
  expectNear(A_j * P, d_j);
  expectNear(A_rho, d_rho);
}

TEST(TwoFrameFactor, AnchorLeftToLaterLeftJacobians) { checkTwoFrame(leftCamera()); }

TEST(TwoFrameFactor, AnchorLeftToLaterRightJacobians) { checkTwoFrame(rightCamera()); }

TEST(TwoFrameFactor, ZeroAtTheTrueMeasurement) {
  const TwoFrameCase c;
  const Vec3 p_w =
      c.T_w_bi * (leftCamera() * (Vec3(c.xy_anchor.x(), c.xy_anchor.y(), 1.0) / c.rho));
  const Vec3 p_cj = (c.T_w_bj * rightCamera()).inverse() * p_w;
  const TwoFrameFactor factor(c.xy_anchor, p_cj.head<2>() / p_cj.z(), leftCamera(), rightCamera(),
                              300.0);
  EXPECT_LT(factor.residual(c.T_w_bi, c.T_w_bj, c.rho).norm(), 1e-9);
}

TEST(StereoAnchorFactor, JacobianAndZeroAtTheTruth) {
  const SE3 T_c1_c0 = rightCamera().inverse() * leftCamera();
  const Vec2 xy(0.1, -0.07);
  const double rho = 1.0 / 2.5;
  const Vec3 p_c1 = T_c1_c0 * (Vec3(xy.x(), xy.y(), 1.0) / rho);
  const Vec2 xy_right = p_c1.head<2>() / p_c1.z();
  const auto eval = [&](const Vec2& meas, double r, double* J) {
    const StereoAnchorFactor factor(xy, meas, T_c1_c0, 300.0);
    const double* params[] = {&r};
    double* jacobians[] = {J};
    Vec2 res;
    factor.Evaluate(params, res.data(), J ? jacobians : nullptr);
    return res;
  };
  EXPECT_LT(eval(xy_right, rho, nullptr).norm(), 1e-9);
  const Vec2 meas = xy_right + Vec2(0.003, -0.002);
  Vec2 J;
  eval(meas, rho, J.data());
  expectNear(J, test::numericJacobian(
                    [&](const Eigen::Matrix<double, 1, 1>& r) { return eval(meas, r[0], nullptr); },
                    Eigen::Matrix<double, 1, 1>(rho)));
}

TEST(MarginalizationFactor, JacobiansOverPoseAndVectorBlocks) {
  double pose[7] = {0.5, -0.2, 1.0, 0, 0, 0, 1};
  Eigen::Map<Quat>(pose + 3) = expQuat(Vec3(0.3, -0.1, 0.2));
  double v[3] = {0.1, 0.2, 0.3};
  auto prior = std::make_shared<MarginalizationPrior>();
  prior->blocks = {{pose, true, 7}, {v, false, 3}};
  Eigen::VectorXd x0_pose(7);
  x0_pose << 0.4, -0.1, 1.1, 0, 0, 0, 1;
  x0_pose.tail<4>() = expQuat(Vec3(0.25, -0.05, 0.1)).coeffs();
  prior->x0 = {x0_pose, Eigen::Vector3d(0.0, 0.1, 0.2)};
  prior->J = Eigen::MatrixXd::Random(9, 9);
  prior->r = Eigen::VectorXd::Random(9);
  const MarginalizationFactor factor(prior);
  const auto residual = [&](const double* p, const double* q) {
    const double* params[] = {p, q};
    Eigen::VectorXd r(9);
    factor.Evaluate(params, r.data(), nullptr);
    return r;
  };
  Eigen::Matrix<double, 9, 7, Eigen::RowMajor> J_pose;
  Eigen::Matrix<double, 9, 3, Eigen::RowMajor> J_v;
  const double* params[] = {pose, v};
  double* jacobians[] = {J_pose.data(), J_v.data()};
  Eigen::VectorXd r(9);
  factor.Evaluate(params, r.data(), jacobians);
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> P;
  imu::PoseManifold().PlusJacobian(pose, P.data());
  expectNear(J_pose * P, test::numericJacobian(
                             [&](const Vec6& d) {
                               double moved[7];
                               imu::PoseManifold().Plus(pose, d.data(), moved);
                               return residual(moved, v);
                             },
                             Vec6::Zero().eval()));
  expectNear(J_v, test::numericJacobian([&](const Vec3& x) { return residual(pose, x.data()); },
                                        Eigen::Map<const Vec3>(v).eval()));
}

}  // namespace
}  // namespace hvio::backend
