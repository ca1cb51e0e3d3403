// The Ceres IMU factor: analytic Jacobians vs central differences at random states, zero
// residual at the true states, and a solve that recovers a perturbed state.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include <ceres/ceres.h>

#include "core/lie.h"
#include "imu/analytic_trajectory.h"
#include "imu/imu_factor.h"
#include "imu/jacobian_error.h"
#include "test_utils.h"

namespace hvio::imu {
namespace {

constexpr int64_t kT0Ns = 1'000'000'000'000'000;
constexpr double kTi = 0.4;
constexpr double kTj = 0.9;

using PoseBlock = std::array<double, kPoseSize>;
using SpeedBiasBlock = std::array<double, kSpeedBiasSize>;

PoseBlock poseBlock(const KeyframeState& s) {
  return {s.p_w_b.x(), s.p_w_b.y(), s.p_w_b.z(), s.q_w_b.x(),
          s.q_w_b.y(), s.q_w_b.z(), s.q_w_b.w()};
}
SpeedBiasBlock speedBiasBlock(const KeyframeState& s) {
  SpeedBiasBlock b;
  Eigen::Map<Vec3>(b.data()) = s.v_w_b;
  Eigen::Map<Vec3>(b.data() + 3) = s.bias.gyro_radps;
  Eigen::Map<Vec3>(b.data() + 6) = s.bias.accel_mps2;
  return b;
}

KeyframeState trueState(const test::AnalyticTrajectory& traj, double t) {
  KeyframeState s;
  s.p_w_b = traj.position(t);
  s.q_w_b = traj.attitude(t);
  s.v_w_b = traj.velocity(t);
  return s;
}

using PoseJacobian = Eigen::Matrix<double, 15, kPoseSize, Eigen::RowMajor>;
using SpeedBiasJacobian = Eigen::Matrix<double, 15, kSpeedBiasSize, Eigen::RowMajor>;
struct Jacobians {
  PoseJacobian pose_i;
  SpeedBiasJacobian speed_bias_i;
  PoseJacobian pose_j;
  SpeedBiasJacobian speed_bias_j;
};

class ImuFactorTest : public ::testing::Test {
 protected:
  ImuFactorTest()
      : preintegration_(makePreintegration()), factor_(&preintegration_, traj_.gravity()) {}

  Preintegration makePreintegration() const {
    const std::vector<ImuSample> s = traj_.samples(kTi, kTj, 200.0, kT0Ns);
    ImuBias b;
    b.gyro_radps = Vec3(0.003, -0.002, 0.001);
    b.accel_mps2 = Vec3(0.05, -0.02, 0.03);
    Preintegration p(s.front(), b, ImuCalibration());
    for (size_t k = 1; k < s.size(); ++k) p.add(s[k]);
    return p;
  }

  Vec15 evaluate(const PoseBlock& pi, const SpeedBiasBlock& si, const PoseBlock& pj,
                 const SpeedBiasBlock& sj, Jacobians* jacobians = nullptr) const {
    const double* params[4] = {pi.data(), si.data(), pj.data(), sj.data()};
    Vec15 r;
    double* J[4] = {nullptr, nullptr, nullptr, nullptr};
    if (jacobians) {
      J[0] = jacobians->pose_i.data();
      J[1] = jacobians->speed_bias_i.data();
      J[2] = jacobians->pose_j.data();
      J[3] = jacobians->speed_bias_j.data();
    }
    EXPECT_TRUE(factor_.Evaluate(params, r.data(), jacobians ? J : nullptr));
    return r;
  }

  test::AnalyticTrajectory traj_;
  Preintegration preintegration_;
  ImuFactor factor_;
};

TEST_F(ImuFactorTest, AnalyticJacobiansMatchNumericAtRandomStates) {
  std::mt19937 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const auto randomVec = [&](double sigma) {
    return Vec3(sigma * gauss(rng), sigma * gauss(rng), sigma * gauss(rng));
  };
  const PoseManifold manifold;
  for (int trial = 0; trial < 20; ++trial) {
    // Random states around the truth: metres, radians, biases of a consumer IMU.
    KeyframeState si = trueState(traj_, kTi);
    KeyframeState sj = trueState(traj_, kTj);
    for (KeyframeState* s : {&si, &sj}) {
      s->p_w_b += randomVec(0.5);
      s->q_w_b = (s->q_w_b * expQuat(randomVec(0.3))).normalized();
      s->v_w_b += randomVec(0.5);
      s->bias.gyro_radps = randomVec(0.01);
      s->bias.accel_mps2 = randomVec(0.1);
    }
    const PoseBlock pi = poseBlock(si);
    const PoseBlock pj = poseBlock(sj);
    const SpeedBiasBlock bi = speedBiasBlock(si);
    const SpeedBiasBlock bj = speedBiasBlock(sj);

    Jacobians J;
    evaluate(pi, bi, pj, bj, &J);
    // Tangent Jacobians as Ceres forms them: ambient Jacobian times the manifold's PlusJacobian.
    const auto poseTangent = [&](const PoseJacobian& ambient, const PoseBlock& x) {
      Eigen::Matrix<double, kPoseSize, 6, Eigen::RowMajor> plus;
      manifold.PlusJacobian(x.data(), plus.data());
      return Eigen::Matrix<double, 15, 6>(ambient * plus);
    };
    const auto perturbedPose = [&](const PoseBlock& x, const Vec6& d) {
      PoseBlock out;
      manifold.Plus(x.data(), d.data(), out.data());
      return out;
    };
    const auto perturbedSpeedBias = [](const SpeedBiasBlock& x, const Vec9& d) {
      SpeedBiasBlock out = x;
      for (size_t k = 0; k < 9; ++k) out[k] += d[static_cast<int>(k)];
      return out;
    };
    const auto num_pi = test::numericJacobian(
        [&](const Vec6& d) { return evaluate(perturbedPose(pi, d), bi, pj, bj); },
        Vec6::Zero().eval());
    const auto num_bi = test::numericJacobian(
        [&](const Vec9& d) { return evaluate(pi, perturbedSpeedBias(bi, d), pj, bj); },
        Vec9::Zero().eval());
    const auto num_pj = test::numericJacobian(
        [&](const Vec6& d) { return evaluate(pi, bi, perturbedPose(pj, d), bj); },
        Vec6::Zero().eval());
    const auto num_bj = test::numericJacobian(
        [&](const Vec9& d) { return evaluate(pi, bi, pj, perturbedSpeedBias(bj, d)); },
        Vec9::Zero().eval());
    EXPECT_LT(test::relativeError(poseTangent(J.pose_i, pi), num_pi), 1e-6) << "trial " << trial;
    EXPECT_LT(test::relativeError(Eigen::Matrix<double, 15, 9>(J.speed_bias_i), num_bi), 1e-6)
        << "trial " << trial;
    EXPECT_LT(test::relativeError(poseTangent(J.pose_j, pj), num_pj), 1e-6) << "trial " << trial;
    EXPECT_LT(test::relativeError(Eigen::Matrix<double, 15, 9>(J.speed_bias_j), num_bj), 1e-6)
        << "trial " << trial;
  }
}

TEST_F(ImuFactorTest, ResidualVanishesAtTheTrueStates) {
  KeyframeState si = trueState(traj_, kTi);
  KeyframeState sj = trueState(traj_, kTj);
  // The samples are bias-free; the pre-integration is linearized at a non-zero bias, so this also
  // exercises the first-order correction back to zero bias.
  const Vec15 r = imuResidual(preintegration_, traj_.gravity(), si, sj);
  // Unwhitened: second-order remainder of the bias correction (~|J| |db|^2 ~ 1e-5) plus the
  // mid-point rule's ~1e-6.
  EXPECT_LT(r.norm(), 1e-4) << r.transpose();
  sj.p_w_b.x() += 0.01;
  EXPECT_GT(imuResidual(preintegration_, traj_.gravity(), si, sj).norm(), 0.009);
}

TEST_F(ImuFactorTest, CeresRecoversAPerturbedState) {
  const KeyframeState truth_i = trueState(traj_, kTi);
  const KeyframeState truth_j = trueState(traj_, kTj);
  PoseBlock pi = poseBlock(truth_i);
  SpeedBiasBlock bi = speedBiasBlock(truth_i);
  KeyframeState start_j = truth_j;
  start_j.p_w_b += Vec3(0.3, -0.2, 0.1);
  start_j.q_w_b = (start_j.q_w_b * expQuat(Vec3(0.05, -0.04, 0.1))).normalized();
  start_j.v_w_b += Vec3(-0.2, 0.1, 0.3);
  PoseBlock pj = poseBlock(start_j);
  SpeedBiasBlock bj = speedBiasBlock(start_j);

  ceres::Problem problem;
  problem.AddParameterBlock(pi.data(), kPoseSize, new PoseManifold());
  problem.AddParameterBlock(pj.data(), kPoseSize, new PoseManifold());
  problem.AddResidualBlock(new ImuFactor(&preintegration_, traj_.gravity()), nullptr, pi.data(),
                           bi.data(), pj.data(), bj.data());
  problem.SetParameterBlockConstant(pi.data());
  problem.SetParameterBlockConstant(bi.data());
  ceres::Solver::Options options;
  options.max_num_iterations = 20;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();
  const KeyframeState& t = truth_j;
  // With state i and its bias fixed, j is determined by the deltas up to the residual at truth
  // (<1e-4, above).
  EXPECT_LT((Eigen::Map<const Vec3>(pj.data()) - t.p_w_b).norm(), 1e-3);
  EXPECT_LT(logQuat(t.q_w_b.conjugate() * Eigen::Map<const Quat>(pj.data() + 3)).norm(), 1e-3);
  EXPECT_LT((Eigen::Map<const Vec3>(bj.data()) - t.v_w_b).norm(), 1e-3);
}

TEST(PoseManifold, MinusInvertsPlusAndJacobiansAreInverse) {
  const PoseManifold m;
  const PoseBlock x = {1.0, -2.0, 0.5, 0.1, -0.3, 0.2, std::sqrt(1.0 - 0.14)};
  const Vec6 d = (Vec6() << 0.1, 0.2, -0.3, 0.05, -0.02, 0.04).finished();
  PoseBlock y;
  m.Plus(x.data(), d.data(), y.data());
  Vec6 back;
  m.Minus(y.data(), x.data(), back.data());
  EXPECT_LT((back - d).norm(), 1e-12);
  Eigen::Matrix<double, kPoseSize, 6, Eigen::RowMajor> plus;
  Eigen::Matrix<double, 6, kPoseSize, Eigen::RowMajor> minus;
  m.PlusJacobian(x.data(), plus.data());
  m.MinusJacobian(x.data(), minus.data());
  EXPECT_LT((minus * plus - Mat6::Identity()).norm(), 1e-12);
  const auto plus_numeric = test::numericJacobian(
      [&](const Vec6& delta) {
        PoseBlock out;
        m.Plus(x.data(), delta.data(), out.data());
        return Eigen::Map<const Eigen::Matrix<double, kPoseSize, 1>>(out.data()).eval();
      },
      Vec6::Zero().eval());
  EXPECT_LT(test::relativeError(plus, plus_numeric), 1e-8);
}

}  // namespace
}  // namespace hvio::imu
