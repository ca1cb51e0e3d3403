// Pre-integration on an analytic trajectory: deltas vs truth, bias Jacobians vs numeric
// differentiation, first-order bias correction vs repropagation, covariance vs Monte Carlo.
#include <gtest/gtest.h>

#include <random>

#include "core/lie.h"
#include "imu/analytic_trajectory.h"
#include "imu/jacobian_error.h"
#include "imu/preintegration.h"
#include "test_utils.h"

namespace hvio::imu {
namespace {

constexpr int64_t kT0Ns = 1'000'000'000'000'000;
constexpr double kRateHz = 200.0;

Preintegration integrate(const std::vector<ImuSample>& samples, const ImuBias& bias,
                         const ImuCalibration& noise = ImuCalibration()) {
  Preintegration p(samples.front(), bias, noise);
  for (size_t k = 1; k < samples.size(); ++k) p.add(samples[k]);
  return p;
}

// [p, theta, v] of deltas, theta relative to `reference`.
Vec9 stackDeltas(const PreintegratedDeltas& d, const Quat& reference) {
  Vec9 out;
  out << d.p_i_j, logQuat(reference.conjugate() * d.q_i_j), d.v_i_j;
  return out;
}

PreintegratedDeltas atLinearization(const Preintegration& p) {
  return {p.deltaQ(), p.deltaV(), p.deltaP()};
}

TEST(Preintegration, DeltasMatchTheTruth) {
  const test::AnalyticTrajectory traj;
  const double t_i = 1.0;
  const double t_j = 1.5;
  const Preintegration p = integrate(traj.samples(t_i, t_j, kRateHz, kT0Ns), ImuBias());
  const double T = t_j - t_i;
  EXPECT_NEAR(p.dtSeconds(), T, 1e-12);
  const Mat3 R_i = traj.attitude(t_i).toRotationMatrix();
  const Vec3& g = traj.gravity();
  const Quat dq_true(R_i.transpose() * traj.attitude(t_j).toRotationMatrix());
  const Vec3 dv_true = R_i.transpose() * (traj.velocity(t_j) - traj.velocity(t_i) - g * T);
  const Vec3 dp_true = R_i.transpose() * (traj.position(t_j) - traj.position(t_i) -
                                          traj.velocity(t_i) * T - 0.5 * g * T * T);
  // The mid-point rule is second order: its error over T is ~ T dt^2 / 12 times the second
  // derivative of the integrand (|d^2 a/dt^2| ~ 1.2 m/s^4, |d^2 w / dt^2| ~ 0.3 rad/s^3 here),
  // i.e. ~1e-6 m/s and 3e-7 rad at 200 Hz; the bounds allow 10x that.
  EXPECT_LT(logQuat(dq_true.conjugate() * p.deltaQ()).norm(), 1e-5);
  EXPECT_LT((p.deltaV() - dv_true).norm(), 1e-5);
  EXPECT_LT((p.deltaP() - dp_true).norm(), 1e-5);
}

TEST(Preintegration, PredictStateFollowsTheTruth) {
  const test::AnalyticTrajectory traj;
  const double t_i = 1.0;
  const double t_j = 1.5;
  // A bias in the samples and the same bias in the start state: the prediction must remove it
  // through the first-order correction (the deltas are linearized at zero bias).
  const ImuBias bias{Vec3(0.003, -0.002, 0.001), Vec3(0.02, -0.01, 0.03)};
  std::vector<ImuSample> samples = traj.samples(t_i, t_j, kRateHz, kT0Ns);
  for (ImuSample& s : samples) {
    s.w_b_radps += bias.gyro_radps;
    s.a_b_mps2 += bias.accel_mps2;
  }
  NavState start = traj.state(t_i, kT0Ns);
  start.bias_gyro_radps = bias.gyro_radps;
  start.bias_accel_mps2 = bias.accel_mps2;
  const NavState end = predictState(start, integrate(samples, ImuBias()), traj.gravity());
  EXPECT_EQ(end.t_ns, samples.back().t_ns);
  EXPECT_TRUE(end.bias_accel_mps2.isApprox(bias.accel_mps2));
  // Mid-point error as above (1e-5) plus the second-order remainder of the bias correction
  // (|J_bg| * |dbg|^2 ~ 1e-5 m over 0.5 s): bounds 1e-4.
  EXPECT_LT(logQuat(traj.attitude(t_j).conjugate() * end.q_w_b).norm(), 1e-4);
  EXPECT_LT((end.v_w_b - traj.velocity(t_j)).norm(), 1e-4);
  EXPECT_LT((end.p_w_b - traj.position(t_j)).norm(), 1e-4);
}

TEST(Preintegration, BiasJacobiansMatchNumericDifferentiation) {
  const test::AnalyticTrajectory traj;
  const std::vector<ImuSample> samples = traj.samples(0.3, 0.8, kRateHz, kT0Ns);
  ImuBias b0;
  b0.gyro_radps = Vec3(0.01, -0.02, 0.005);
  b0.accel_mps2 = Vec3(0.1, 0.05, -0.08);
  const Preintegration p = integrate(samples, b0);
  const Quat& q0 = p.deltaQ();
  const auto deltas_at = [&](const Vec6& d) {
    ImuBias b = b0;
    b.gyro_radps += d.head<3>();
    b.accel_mps2 += d.tail<3>();
    return stackDeltas(atLinearization(integrate(samples, b)), q0);
  };
  const Eigen::Matrix<double, 9, 6> numeric =
      test::numericJacobian(deltas_at, Vec6::Zero().eval(), 1e-5);
  Eigen::Matrix<double, 9, 6> analytic;
  analytic.topRows<3>() = p.jacobian().block<3, 6>(kP, kBg);
  analytic.middleRows<3>(3) = p.jacobian().block<3, 6>(kR, kBg);
  analytic.bottomRows<3>() = p.jacobian().block<3, 6>(kV, kBg);
  // The step Jacobians are the exact derivatives of the discrete step, so only the numeric
  // differentiation's truncation (~h^2) and rounding remain.
  EXPECT_LT(test::relativeError(analytic, numeric), 1e-6) << analytic << "\n\n" << numeric;
}

TEST(Preintegration, FirstOrderCorrectionApproximatesRepropagation) {
  const test::AnalyticTrajectory traj;
  const std::vector<ImuSample> samples = traj.samples(0.0, 0.5, kRateHz, kT0Ns);
  Preintegration p = integrate(samples, ImuBias());
  ImuBias b;
  b.gyro_radps = Vec3(2e-3, -1e-3, 1.5e-3);
  b.accel_mps2 = Vec3(0.02, -0.03, 0.01);
  const Quat q0 = p.deltaQ();
  const Vec9 original = stackDeltas(atLinearization(p), q0);
  const Vec9 corrected = stackDeltas(p.corrected(b), q0);
  p.repropagate(b);
  const Vec9 repropagated = stackDeltas(atLinearization(p), q0);
  // The correction is exact to first order: what remains is second order in the bias change,
  // under 1 % of the change itself at these bias steps.
  EXPECT_LT((corrected - repropagated).norm(), 0.01 * (repropagated - original).norm());
  EXPECT_GT((repropagated - original).norm(), 1e-3);
  EXPECT_EQ(p.linearizationBias().gyro_radps, b.gyro_radps);
  // And repropagation equals a fresh integration at that bias.
  const Preintegration fresh = integrate(samples, b);
  EXPECT_LT((stackDeltas(atLinearization(fresh), q0) - repropagated).norm(), 1e-12);
  EXPECT_LT((fresh.covariance() - p.covariance()).norm(), 1e-15);
}

TEST(Preintegration, RepropagationThresholds) {
  const test::AnalyticTrajectory traj;
  const Preintegration p = integrate(traj.samples(0.0, 0.1, kRateHz, kT0Ns), ImuBias());
  const ImuParams params;
  ImuBias b;
  b.gyro_radps = Vec3(0.5 * params.repropagate_gyro_bias_radps, 0, 0);
  EXPECT_FALSE(needsRepropagation(p, b, params));
  b.gyro_radps = Vec3(2.0 * params.repropagate_gyro_bias_radps, 0, 0);
  EXPECT_TRUE(needsRepropagation(p, b, params));
  b = ImuBias();
  b.accel_mps2 = Vec3(0, 0, 2.0 * params.repropagate_accel_bias_mps2);
  EXPECT_TRUE(needsRepropagation(p, b, params));
}

TEST(Preintegration, CovarianceMatchesMonteCarlo) {
  const test::AnalyticTrajectory traj;
  const std::vector<ImuSample> clean = traj.samples(0.2, 0.45, kRateHz, kT0Ns);
  ImuCalibration noise;
  noise.gyro_random_walk = 0.0;  // white noise only: the bias stays at its linearization value
  noise.accel_random_walk = 0.0;
  const Preintegration reference = integrate(clean, ImuBias(), noise);
  const double dt = 1.0 / kRateHz;
  std::mt19937 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double sigma_a = noise.accel_noise_density / std::sqrt(dt);
  const double sigma_g = noise.gyro_noise_density / std::sqrt(dt);
  constexpr int kRuns = 400;
  Mat9 sample_cov = Mat9::Zero();
  for (int run = 0; run < kRuns; ++run) {
    std::vector<ImuSample> noisy = clean;
    for (ImuSample& s : noisy) {
      for (int k = 0; k < 3; ++k) {
        s.a_b_mps2[k] += sigma_a * gauss(rng);
        s.w_b_radps[k] += sigma_g * gauss(rng);
      }
    }
    const Preintegration p = integrate(noisy, ImuBias(), noise);
    const Vec9 e = stackDeltas(atLinearization(p), reference.deltaQ()) -
                   stackDeltas(atLinearization(reference), reference.deltaQ());
    sample_cov += e * e.transpose() / kRuns;
  }
  // A variance estimated from 400 runs has a relative standard deviation of sqrt(2/400) = 7 %;
  // 25 % is 3.5 of those.
  for (int k = 0; k < 9; ++k) {
    const double predicted = reference.covariance()(k, k);
    EXPECT_NEAR(sample_cov(k, k) / predicted, 1.0, 0.25) << "state " << k;
  }
}

TEST(Preintegration, SqrtInformationWhitensTheCovariance) {
  const test::AnalyticTrajectory traj;
  Preintegration p = integrate(traj.samples(0.2, 0.7, kRateHz, kT0Ns), ImuBias());
  const auto check = [](const Preintegration& q) {
    const Mat15& U = q.sqrtInformation();
    EXPECT_LT((U * q.covariance() * U.transpose() - Mat15::Identity()).norm(), 1e-6);
    EXPECT_LT(U.triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm(), 1e-15);
  };
  check(p);
  ImuBias b;
  b.gyro_radps = Vec3(0.01, 0, 0);
  p.repropagate(b);
  check(p);
}

TEST(Preintegration, RejectsSamplesOutOfOrder) {
  const test::AnalyticTrajectory traj;
  const std::vector<ImuSample> s = traj.samples(0.0, 0.1, kRateHz, kT0Ns);
  Preintegration p(s[1], ImuBias(), ImuCalibration());
  EXPECT_THROW(p.add(s[0]), std::invalid_argument);
  EXPECT_THROW(p.add(s[1]), std::invalid_argument);
}

}  // namespace
}  // namespace hvio::imu
