// Both initializers on the synthetic take-off (synthetic_window.h): exact recovery without
// noise, bounded errors with 0.5 px of noise, gyroscope-bias recovery, the motion-field velocity,
// failures on poor data and the programming errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "core/time.h"
#include "init/imu_scale.h"
#include "init/initializer.h"
#include "init/motion_field.h"
#include "synthetic_window.h"

namespace hvio::init {
namespace {

const Vec3 kGravity(0, 0, -9.81);

struct Errors {
  double position_m = 0.0;  // max over the window
  double rotation_rad = 0.0;
  double velocity_mps = 0.0;
};

Errors maxErrors(const InitResult& r, const test::SyntheticWindow& s) {
  Errors e;
  for (size_t k = 0; k < s.truth.size(); ++k) {
    const NavState& a = r.states[k];
    const NavState& b = s.truth[k];
    EXPECT_EQ(a.t_ns, b.t_ns);
    e.position_m = std::max(e.position_m, (a.p_w_b - b.p_w_b).norm());
    e.rotation_rad = std::max(e.rotation_rad, logQuat(a.q_w_b.conjugate() * b.q_w_b).norm());
    e.velocity_mps = std::max(e.velocity_mps, (a.v_w_b - b.v_w_b).norm());
  }
  return e;
}

InitParams params(InitMethod method) {
  InitParams p;
  p.method = method;
  return p;
}

InitParams homographyScaledBy(ScaleSource source) {
  InitParams p = params(InitMethod::kHomography);
  p.scale_source = source;
  return p;
}

// Feature velocities over 0.1 ms, for the tests of the model's exactness (the 50 ms interval's
// second-order remainder, ~2e-4 m/s, is
// MotionField.TheIntervalsMidpointMatchesBackwardDifferences).
const test::SyntheticOptions kInstantVelocities = [] {
  test::SyntheticOptions o;
  o.feature_interval_s = 1e-4;
  return o;
}();

// Eq. 8's scale: keyframe 0's camera distance to the ground plane z = 0.
double firstPlaneDistance(const test::SyntheticWindow& s) {
  return (SE3(s.truth[0].q_w_b, s.truth[0].p_w_b) * s.calib.cam0.T_b_c).translation().z();
}

TEST(HomographyInitializer, NoiseFreeRecoversPosesScaleAndVelocities) {
  const test::SyntheticWindow s = test::makeSyntheticWindow(kInstantVelocities);
  const InitResult r = initialize(params(InitMethod::kHomography), s.window, s.calib, kGravity);
  ASSERT_TRUE(r.success) << r.failure;
  ASSERT_EQ(r.states.size(), s.window.size());
  const Errors e = maxErrors(r, s);
  std::printf("homography, noise-free: max errors %.2e m, %.2e rad, %.2e m/s, bias %.2e rad/s\n",
              e.position_m, e.rotation_rad, e.velocity_mps, r.bias.gyro_radps.norm());
  // Exact data: what remains is the double-precision estimation chained over 9 pairs.
  EXPECT_LT(e.position_m, 1e-6);
  EXPECT_LT(e.rotation_rad, 1e-6);
  // The measured velocities are backward differences over 0.1 ms and the motion field over
  // that interval is exact for a plane to second order (~1e-10): the chained poses remain.
  EXPECT_LT(e.velocity_mps, 1e-5);
  // Zero true bias; the residual is the mid-point rule's rotation error on the rocking motion
  // (jerk ~0.4 rad/s^3: ~dt^3 x 0.4 / 12 ~ 4e-9 rad per 5 ms step, 40 steps per 0.2 s pair):
  // up to ~1e-6 rad/s.
  EXPECT_LT(r.bias.gyro_radps.norm(), 1e-6);
  ASSERT_TRUE(r.scale);
  EXPECT_NEAR(*r.scale, firstPlaneDistance(s), 1e-6);
  EXPECT_EQ(r.homography_inliers, static_cast<int>(r.homography_indicator.size()));
  EXPECT_EQ(std::count(r.chosen_solution.begin(), r.chosen_solution.end(), ','),
            static_cast<long>(s.window.size()) - 2);
  EXPECT_EQ(r.imu_velocity_frames, 0);
  // The world frame is kept: frame 0 is its IMU-only pose.
  EXPECT_LT((r.states[0].p_w_b - s.window[0].state.p_w_b).norm(), 1e-12);
}

TEST(HomographyInitializer, RecoversASyntheticGyroBias) {
  test::SyntheticOptions o;
  o.gyro_bias_radps = Vec3(0.01, -0.02, 0.015);
  const test::SyntheticWindow s = test::makeSyntheticWindow(o);
  const InitResult r = initialize(params(InitMethod::kHomography), s.window, s.calib, kGravity);
  ASSERT_TRUE(r.success) << r.failure;
  const double bias_error = (r.bias.gyro_radps - o.gyro_bias_radps).norm();
  const Errors e = maxErrors(r, s);
  std::printf("homography, gyro bias 0.027 rad/s: bias error %.2e rad/s, velocity %.2e m/s\n",
              bias_error, e.velocity_mps);
  // The pre-integration is linearized at 0 and corrected to first order; the second
  // Gauss-Newton step re-evaluates the residual with the correction, leaving the second-order
  // term (~|J b|^2 / 2 ~ 1e-5 rad over 0.2 s) of the first-order model: ~1e-5 rad/s. Bound
  // 1e-4 rad/s, a fifth of the 5e-4 rad/s to which an in-flight gyro bias is worth knowing.
  EXPECT_LT(bias_error, 1e-4);
  EXPECT_EQ(r.states[3].bias_gyro_radps, r.bias.gyro_radps);
  // The motion field uses the bias-corrected rate: 1e-4 rad/s of rate error moves a point at
  // depth z ~ 3 m by ~3e-4 m/s.
  EXPECT_LT(e.velocity_mps, 1e-3);
}

TEST(HomographyInitializer, HalfPixelNoise) {
  test::SyntheticOptions o;
  o.noise_px = 0.5;
  o.velocity_noise_px_per_s = 3.0;
  const test::SyntheticWindow s = test::makeSyntheticWindow(o);
  const InitResult r = initialize(params(InitMethod::kHomography), s.window, s.calib, kGravity);
  ASSERT_TRUE(r.success) << r.failure;
  const Errors e = maxErrors(r, s);
  std::printf(
      "homography, 0.5 px: max errors %.3f m, %.4f rad, %.3f m/s; bias %.4f rad/s; scale %.3f "
      "(truth %.3f)\n",
      e.position_m, e.rotation_rad, e.velocity_mps, r.bias.gyro_radps.norm(), r.scale.value_or(0.0),
      firstPlaneDistance(s));
  // Per pair (test_homography): rotation ~2e-3 rad one sigma (measured up to 7e-3), translation
  // ~1 cm. The pair errors are correlated (the rotation-translation ambiguity lies along the
  // same climb direction for every pair), so they add up nearly linearly over the 9 pairs:
  // up to ~9 x 7e-3 = 0.063 rad; bound 0.07 rad. Position: the translation errors plus the
  // attitude error times the 0.2-0.4 m steps, summed: ~9 x (1.7 cm + 0.06 x 0.3 m) ~ 0.3 m in
  // the worst case; bound 0.3 m.
  EXPECT_LT(e.rotation_rad, 0.07);
  EXPECT_LT(e.position_m, 0.3);
  // Velocity: ~150 features x 2 components of 3 px/s (7.5e-3 normalized/s) at depths 1-4 m
  // average to ~1 cm/s; the attitude error (< 0.07 rad) turns the 1.2-1.5 m/s velocity by up to
  // 0.1 m/s and the plane's normal (< 0.1) and distance (< 10 %) errors scale it by up to ~10 %:
  // bound 0.3 m/s.
  EXPECT_LT(e.velocity_mps, 0.3);
  // Gyro bias from rotations good to ~5e-3 rad per 0.2 s pair, averaged over 9: ~1e-2 rad/s.
  EXPECT_LT(r.bias.gyro_radps.norm(), 0.03);
  // Eq. 8 stacked over 9 pairs of 0.23-0.4 m steps against PnP positions good to a few cm
  // (PnpInitializer.HalfPixelNoiseAndGyroBias): ~2-3 % of scale; bound 10 %.
  ASSERT_TRUE(r.scale);
  EXPECT_NEAR(*r.scale, firstPlaneDistance(s), 0.1 * firstPlaneDistance(s));
  // Eq. 21 of inliers is below the RANSAC threshold (1 px).
  for (double ind : r.homography_indicator) EXPECT_LT(ind, 1.0 / s.calib.cam0.model.fu());
}

InitParams gyroParams(bool fix_prior_normal) {
  InitParams p;
  p.homography_rotation = HomographyRotation::kGyro;
  p.fix_prior_normal = fix_prior_normal;
  return p;
}

TEST(GyroHomographyInitializer, NoiseFreeRecoversPosesScaleAndVelocities) {
  const test::SyntheticWindow s = test::makeSyntheticWindow(kInstantVelocities);
  const InitResult r = initialize(gyroParams(false), s.window, s.calib, kGravity);
  ASSERT_TRUE(r.success) << r.failure;
  const Errors e = maxErrors(r, s);
  std::printf("gyro-aided, noise-free: max errors %.2e m, %.2e rad, %.2e m/s, bias %.2e rad/s\n",
              e.position_m, e.rotation_rad, e.velocity_mps, r.bias.gyro_radps.norm());
  // The rotations are the pre-integration's, whose mid-point rule leaves ~1e-7 rad per pair on
  // the rocking motion (HomographyInitializer.NoiseFreeRecoversPosesScaleAndVelocities): chained
  // over 9 pairs and turned into the fitted translations and normals (divided by |t| / d ~ 0.2),
  // ~1e-6; bounds 1e-5.
  EXPECT_LT(e.position_m, 1e-5);
  EXPECT_LT(e.rotation_rad, 1e-5);
  EXPECT_LT(e.velocity_mps, 1e-4);
  ASSERT_TRUE(r.scale);
  EXPECT_NEAR(*r.scale, firstPlaneDistance(s), 1e-5);
  EXPECT_EQ(r.chosen_solution, "gyro");
  EXPECT_EQ(r.homography_inliers, static_cast<int>(r.homography_indicator.size()));
  EXPECT_GT(r.homography_inliers, 0);
}

TEST(GyroHomographyInitializer, FixedPriorNormalCarriesTheAttitudeError) {
  const test::SyntheticWindow s = test::makeSyntheticWindow({});
  const InitResult r = initialize(gyroParams(true), s.window, s.calib, kGravity);
  ASSERT_TRUE(r.success) << r.failure;
  const Errors e = maxErrors(r, s);
  std::printf("gyro-aided, prior normal fixed, noise-free: max errors %.2e m, %.2e rad\n",
              e.position_m, e.rotation_rad);
  // The rotations are still the gyro's; the prior normals come from the IMU-only attitudes,
  // 0.01 rad off for frames 1.. (synthetic_window.h), which the fitted translations absorb:
  // an error well above the free normal's and below the 0.01 rad times the 0.2-0.4 m steps
  // summed over 9 pairs, ~3 cm (measured 0.9 mm: the step's direction hardly depends on n).
  EXPECT_LT(e.rotation_rad, 1e-5);
  EXPECT_GT(e.position_m, 1e-4);
  EXPECT_LT(e.position_m, 0.05);
}

TEST(GyroHomographyInitializer, HalfPixelNoise) {
  test::SyntheticOptions o;
  o.noise_px = 0.5;
  o.velocity_noise_px_per_s = 3.0;
  const test::SyntheticWindow s = test::makeSyntheticWindow(o);
  const InitResult decomposition =
      initialize(params(InitMethod::kHomography), s.window, s.calib, kGravity);
  const InitResult r = initialize(gyroParams(false), s.window, s.calib, kGravity);
  ASSERT_TRUE(decomposition.success) << decomposition.failure;
  ASSERT_TRUE(r.success) << r.failure;
  const Errors d = maxErrors(decomposition, s);
  const Errors e = maxErrors(r, s);
  std::printf(
      "0.5 px, max errors: decomposition %.3f m, %.4f rad, %.3f m/s; gyro-aided %.3f m, %.1e "
      "rad, %.3f m/s\n",
      d.position_m, d.rotation_rad, d.velocity_mps, e.position_m, e.rotation_rad, e.velocity_mps);
  // The attitudes are the pre-integrated gyro's (exact samples here), not the chained
  // decompositions' (up to 0.07 rad, HomographyInitializer.HalfPixelNoise).
  EXPECT_LT(e.rotation_rad, 1e-5);
  EXPECT_LT(e.rotation_rad, 0.01 * d.rotation_rad);
  // Position: the per-pair translations (~1 cm, test_homography) summed over 9 pairs without the
  // attitude error's lever: bound 0.1 m.
  EXPECT_LT(e.position_m, 0.1);
  EXPECT_LT(e.velocity_mps, 0.3);
}

TEST(PnpInitializer, NoiseFreeRecoversPosesAndKeepsImuVelocities) {
  const test::SyntheticWindow s = test::makeSyntheticWindow({});
  const InitResult r = initialize(params(InitMethod::kPnp), s.window, s.calib, kGravity);
  ASSERT_TRUE(r.success) << r.failure;
  const Errors e = maxErrors(r, s);
  std::printf("pnp, noise-free: max errors %.2e m, %.2e rad\n", e.position_m, e.rotation_rad);
  EXPECT_LT(e.position_m, 1e-6);
  EXPECT_LT(e.rotation_rad, 1e-6);
  EXPECT_LT(r.bias.gyro_radps.norm(), 1e-6);
  for (size_t k = 0; k < s.window.size(); ++k) {
    EXPECT_EQ(r.states[k].v_w_b, s.window[k].state.v_w_b);
  }
  EXPECT_EQ(r.chosen_solution, "pnp");
  EXPECT_FALSE(r.scale);
  EXPECT_EQ(r.homography_inliers, 0);
  EXPECT_TRUE(r.homography_indicator.empty());
}

TEST(PnpInitializer, HalfPixelNoiseAndGyroBias) {
  test::SyntheticOptions o;
  o.noise_px = 0.5;
  o.gyro_bias_radps = Vec3(0.01, -0.02, 0.015);
  const test::SyntheticWindow s = test::makeSyntheticWindow(o);
  const InitResult r = initialize(params(InitMethod::kPnp), s.window, s.calib, kGravity);
  ASSERT_TRUE(r.success) << r.failure;
  const Errors e = maxErrors(r, s);
  std::printf("pnp, 0.5 px: max errors %.3f m, %.4f rad; bias error %.4f rad/s\n", e.position_m,
              e.rotation_rad, (r.bias.gyro_radps - o.gyro_bias_radps).norm());
  // Stereo depth at 1-4 m with a 0.1 m baseline and f ~ 400 px: 0.7 px of disparity noise is
  // 1.5-25 % of depth per point, averaged over ~100 points per PnP; each pose carries the error
  // of the map it was solved against, which was triangulated at the previous poses, so the
  // errors accumulate along the window like the homography chain's: ~5e-3 rad per keyframe,
  // up to ~0.045 rad and a few cm per keyframe. Bounds 0.05 rad and 0.3 m.
  EXPECT_LT(e.rotation_rad, 0.05);
  EXPECT_LT(e.position_m, 0.3);
  EXPECT_LT((r.bias.gyro_radps - o.gyro_bias_radps).norm(), 0.03);
}

// Keyframe k's true pose, rate and ground plane z = 0.
MotionFieldFrame trueMotionFieldFrame(const test::SyntheticWindow& s, size_t k) {
  const SE3 T_w_b(s.truth[k].q_w_b, s.truth[k].p_w_b);
  const SE3 T_w_c = T_w_b * s.calib.cam0.T_b_c;
  return {T_w_b, s.calib.cam0.T_b_c, s.w_b_true[k], T_w_c.rotation().transpose() * Vec3(0, 0, -1),
          T_w_c.translation().z()};
}

TEST(MotionField, RecoversTheVelocityDespiteOutliers) {
  // The instantaneous motion field.
  const test::SyntheticWindow s = test::makeSyntheticWindow(kInstantVelocities);
  const size_t k = 5;
  const NavState& truth = s.truth[k];
  MotionFieldFrame frame = trueMotionFieldFrame(s, k);
  std::vector<FeatureVelocity> features;
  for (const auto& f : s.window[k].features.features) {
    features.push_back({f.xy, f.velocity_xy_per_s});
  }
  // Every tenth measurement grossly wrong (a bad track): 50 px/s.
  for (size_t n = 0; n < features.size(); n += 10) {
    features[n].velocity_xy_per_s += Vec2(0.12, -0.1);
  }
  const double huber = 5.0 / s.calib.cam0.model.fu();
  const auto v = solveVelocity(frame, features, Vec3::Zero(), huber, 10);
  ASSERT_TRUE(v);
  // The rotation (0.3 rad/s of yaw, rocking) is in the motion field: without it the fit would
  // be off by ~w z ~ 0.3 * 3 m ~ 1 m/s. With Huber the 10 % outliers weigh as inliers with a
  // residual of 5 px/s each: their pull is ~0.1 * 5 px/s / (f / z) ~ 4e-3 m/s.
  EXPECT_LT((*v - truth.v_w_b).norm(), 0.02);
  frame.w_b_radps.setZero();
  const auto no_rotation = solveVelocity(frame, features, Vec3::Zero(), huber, 10);
  ASSERT_TRUE(no_rotation);
  EXPECT_GT((*no_rotation - truth.v_w_b).norm(), 0.1);
  EXPECT_FALSE(solveVelocity(frame,
                             std::vector<FeatureVelocity>(features.begin(), features.begin() + 5),
                             Vec3::Zero(), huber, 10));
}

// The front end's velocities are backward differences over the 50 ms frame interval: the field
// at the interval's midpoint (solveVelocityOverInterval) recovers the velocity at its end to
// second order; the field at the end, even with the interval's mean rate, is off by the half
// interval's acceleration, rotation and climb (here 0.5 m/s^2, 0.3 rad/s, 1 m/s at ~1.3 m).
// solveVelocity's covariance against the spread of 500 fits with 3 px/s of noise on the
// features' velocities (the front end's, lib/frontend figures).
TEST(MotionField, CovarianceMatchesTheSpread) {
  const test::SyntheticWindow s = test::makeSyntheticWindow(kInstantVelocities);
  const size_t k = 5;
  const NavState& truth = s.truth[k];
  const MotionFieldFrame frame = trueMotionFieldFrame(s, k);
  const double sigma = 3.0 / s.calib.cam0.model.fu();
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, sigma);
  constexpr int kRuns = 500;
  Mat3 spread = Mat3::Zero();
  Mat3 predicted = Mat3::Zero();
  for (int run = 0; run < kRuns; ++run) {
    std::vector<FeatureVelocity> features;
    for (const auto& f : s.window[k].features.features) {
      features.push_back({f.xy, f.velocity_xy_per_s + Vec2(noise(rng), noise(rng))});
    }
    Mat3 covariance;
    const auto v = solveVelocity(frame, features, Vec3::Zero(), 5.0 / s.calib.cam0.model.fu(), 10,
                                 &covariance);
    ASSERT_TRUE(v);
    spread += (*v - truth.v_w_b) * (*v - truth.v_w_b).transpose() / kRuns;
    predicted += covariance / kRuns;
  }
  std::printf(
      "motion-field velocity deviation: spread %.4f %.4f %.4f, predicted %.4f %.4f %.4f m/s\n",
      std::sqrt(spread(0, 0)), std::sqrt(spread(1, 1)), std::sqrt(spread(2, 2)),
      std::sqrt(predicted(0, 0)), std::sqrt(predicted(1, 1)), std::sqrt(predicted(2, 2)));
  // 500 runs estimate a deviation to 3 % (1 sigma); the Huber weights at 5 px/s touch ~10 % of
  // the features. Bounds: 20 %.
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(std::sqrt(spread(axis, axis) / predicted(axis, axis)), 1.0, 0.2) << axis;
  }
}

TEST(MotionField, TheIntervalsMidpointMatchesBackwardDifferences) {
  const test::SyntheticWindow s = test::makeSyntheticWindow({});
  const Vec3 g_w(0, 0, -9.81);
  const double huber = 5.0 / s.calib.cam0.model.fu();
  for (size_t k : {size_t{0}, size_t{5}, size_t{9}}) {
    const NavState& truth = s.truth[k];
    const SE3 T_w_b(truth.q_w_b, truth.p_w_b);
    const SE3 T_w_c = T_w_b * s.calib.cam0.T_b_c;
    const imu::Preintegration& interval = *s.window[k].imu_over_feature_interval;
    const MotionFieldFrame end{
        T_w_b, s.calib.cam0.T_b_c, logQuat(interval.deltaQ()) / interval.dtSeconds(),
        T_w_c.rotation().transpose() * Vec3(0, 0, -1), T_w_c.translation().z()};
    std::vector<FeatureVelocity> features;
    for (const auto& f : s.window[k].features.features) {
      features.push_back({f.xy, f.velocity_xy_per_s});
    }
    const auto v_mid =
        solveVelocityOverInterval(end, interval.corrected(imu::ImuBias()), interval.dtSeconds(),
                                  g_w, features, Vec3::Zero(), huber, 10);
    const auto v_end = solveVelocity(end, features, Vec3::Zero(), huber, 10);
    ASSERT_TRUE(v_mid && v_end);
    EXPECT_LT((*v_mid - truth.v_w_b).norm(), 2e-3) << k;
    EXPECT_GT((*v_end - truth.v_w_b).norm(), 0.01) << k;
  }
}

// The alignment's bias is good to ~3e-4 rad/s, the visual rotations' at 0.5 px to ~1e-2 rad/s
// (HalfPixelNoise): `static` keeps the first, `visual` takes the second, `fused` weighs both by
// their information and stays near the alignment's. Both methods, the same rule.
TEST(GyroBias, StaticKeepsAndFusedWeighsTheAlignmentsBias) {
  test::SyntheticOptions o;
  o.noise_px = 0.5;
  o.gyro_bias_radps = Vec3(0.004, -0.005, 0.006);
  test::SyntheticWindow s = test::makeSyntheticWindow(o);
  const Vec3 alignment_bias = o.gyro_bias_radps + Vec3(2e-4, -1e-4, 2e-4);
  for (WindowFrame& f : s.window) {
    f.state.bias_gyro_radps = alignment_bias;
    f.bias_gyro_sigma_radps = 3e-4;
  }
  for (InitMethod method : {InitMethod::kHomography, InitMethod::kPnp}) {
    InitParams p = params(method);
    double error[3] = {0.0, 0.0, 0.0};
    for (GyroBiasSource source :
         {GyroBiasSource::kVisual, GyroBiasSource::kStatic, GyroBiasSource::kFused}) {
      p.gyro_bias = source;
      const InitResult r = initialize(p, s.window, s.calib, kGravity);
      ASSERT_TRUE(r.success) << r.failure;
      EXPECT_EQ(r.bias_gyro_before_radps, alignment_bias);
      error[static_cast<int>(source)] = (r.bias.gyro_radps - o.gyro_bias_radps).norm();
      if (source == GyroBiasSource::kStatic) {
        EXPECT_EQ(r.bias.gyro_radps, alignment_bias);
      }
    }
    std::printf("%s, 0.5 px, gyro bias error: visual %.2e, static %.2e, fused %.2e rad/s\n",
                initMethodName(method), error[0], error[1], error[2]);
    EXPECT_GT(error[0], 3e-3);
    EXPECT_LT(error[2], 1e-3);
    EXPECT_LT(error[2], error[0] / 5.0);
  }
  // The prior's weight decides: a loose prior gives the visual bias, comparable information a
  // bias strictly between the two, an unknown deviation (0, after a reset) the visual bias.
  InitParams p = params(InitMethod::kPnp);
  p.gyro_bias = GyroBiasSource::kVisual;
  const Vec3 visual = initialize(p, s.window, s.calib, kGravity).bias.gyro_radps;
  p.gyro_bias = GyroBiasSource::kFused;
  const auto fusedWithSigma = [&](double sigma_radps) {
    s.window[0].bias_gyro_sigma_radps = sigma_radps;
    const InitResult r = initialize(p, s.window, s.calib, kGravity);
    EXPECT_TRUE(r.success) << r.failure;
    return r.bias.gyro_radps;
  };
  EXPECT_LT((fusedWithSigma(1e3) - visual).norm(), 1e-9);
  EXPECT_EQ(fusedWithSigma(0.0), visual);
  const Vec3 between = fusedWithSigma(0.01);
  const double span = (visual - alignment_bias).norm();
  EXPECT_GT((between - visual).norm(), 0.05 * span);
  EXPECT_GT((between - alignment_bias).norm(), 0.05 * span);
  EXPECT_LT((between - visual).norm() + (between - alignment_bias).norm(), 1.2 * span);
}

// scale_source: plane takes the scale from every keyframe's stereo points and runs no PnP: exact
// on exact views, and it initializes where too few stereo points are seen again for PnP.
TEST(HomographyInitializer, PlaneScaleNeedsNoPnp) {
  test::SyntheticWindow s = test::makeSyntheticWindow(kInstantVelocities);
  InitParams p = homographyScaledBy(ScaleSource::kPlane);
  const InitResult r = initialize(p, s.window, s.calib, kGravity);
  ASSERT_TRUE(r.success) << r.failure;
  const Errors e = maxErrors(r, s);
  EXPECT_LT(e.position_m, 1e-6);
  EXPECT_LT(e.velocity_mps, 1e-5);
  ASSERT_TRUE(r.scale && r.scale_plane_m);
  EXPECT_NEAR(*r.scale, firstPlaneDistance(s), 1e-6);
  EXPECT_EQ(*r.scale, *r.scale_plane_m);
  EXPECT_FALSE(r.scale_eq8_m);
  // Six stereo points per keyframe (the same ids in every keyframe): PnP finds at most six,
  // fewer than min_pnp_points.
  for (WindowFrame& f : s.window) {
    int kept = 0;
    for (auto& obs : f.features.features) {
      if (obs.right && kept++ >= 6) obs.right.reset();
    }
  }
  const InitResult eq8 = initialize(params(InitMethod::kHomography), s.window, s.calib, kGravity);
  EXPECT_FALSE(eq8.success);
  EXPECT_NE(eq8.failure.find("PnP failed"), std::string::npos) << eq8.failure;
  const InitResult plane = initialize(p, s.window, s.calib, kGravity);
  ASSERT_TRUE(plane.success) << plane.failure;
  EXPECT_NEAR(*plane.scale, firstPlaneDistance(s), 1e-6);
  p.min_plane_points = 7;
  const InitResult none = initialize(p, s.window, s.calib, kGravity);
  EXPECT_FALSE(none.success);
  EXPECT_NE(none.failure.find("no keyframe has 7 stereo points"), std::string::npos)
      << none.failure;
}

// scale_source: imu aligns the up-to-scale chain with the pre-integrated IMU and needs no stereo
// point: exact on exact views (the synthetic climb accelerates at 0.55 m/s^2); without any
// stereo point eq. 8 fails on PnP, and with imu_scale_fallback it takes the IMU's scale.
TEST(HomographyInitializer, ImuScaleNeedsNoStereo) {
  test::SyntheticWindow s = test::makeSyntheticWindow(kInstantVelocities);
  InitParams p = homographyScaledBy(ScaleSource::kImu);
  const InitResult r = initialize(p, s.window, s.calib, kGravity);
  ASSERT_TRUE(r.success) << r.failure;
  ASSERT_TRUE(r.scale && r.scale_imu_m && r.scale_imu_sigma_m);
  std::printf("IMU scale, noise-free: %.6f m (truth %.6f), sigma %.2e m\n", *r.scale_imu_m,
              firstPlaneDistance(s), *r.scale_imu_sigma_m);
  // What remains is the mid-point rule's integration error over the 0.2 s pairs (5 ms steps).
  EXPECT_NEAR(*r.scale, firstPlaneDistance(s), 1e-4);
  EXPECT_EQ(r.scale_source, "imu");
  EXPECT_LT(maxErrors(r, s).position_m, 1e-4);
  for (WindowFrame& f : s.window) {
    for (auto& obs : f.features.features) obs.right.reset();
  }
  const InitResult stereo_only =
      initialize(params(InitMethod::kHomography), s.window, s.calib, kGravity);
  EXPECT_FALSE(stereo_only.success);
  EXPECT_NE(stereo_only.failure.find("PnP failed on 0"), std::string::npos) << stereo_only.failure;
  for (ScaleSource source : {ScaleSource::kEq8, ScaleSource::kPlane}) {
    InitParams fallback = homographyScaledBy(source);
    fallback.imu_scale_fallback = true;
    const InitResult f = initialize(fallback, s.window, s.calib, kGravity);
    ASSERT_TRUE(f.success) << f.failure;
    EXPECT_EQ(f.scale_source, "imu");
    EXPECT_EQ(*f.scale, *r.scale);
    EXPECT_FALSE(f.scale_plane_m);
  }
  // With 0.5 px, on the gyro-aided chain (the decomposition's translations are off by ~0.14 m
  // here, HalfPixelNoise): the scale within three of its deviations; a bound on the deviation
  // below it fails.
  p.homography_rotation = HomographyRotation::kGyro;
  test::SyntheticOptions noisy;
  noisy.noise_px = 0.5;
  noisy.velocity_noise_px_per_s = 3.0;
  const test::SyntheticWindow n = test::makeSyntheticWindow(noisy);
  const InitResult loose = initialize(p, n.window, n.calib, kGravity);
  ASSERT_TRUE(loose.success) << loose.failure;
  std::printf("IMU scale, 0.5 px: %.4f m (truth %.4f), sigma %.2e m\n", *loose.scale_imu_m,
              firstPlaneDistance(n), *loose.scale_imu_sigma_m);
  EXPECT_GT(*loose.scale_imu_sigma_m, 0.0);
  EXPECT_LT(std::abs(*loose.scale - firstPlaneDistance(n)), 3.0 * *loose.scale_imu_sigma_m + 1e-3);
  p.max_imu_scale_sigma = 0.5 * *loose.scale_imu_sigma_m / *loose.scale_imu_m;
  const InitResult tight = initialize(p, n.window, n.calib, kGravity);
  EXPECT_FALSE(tight.success);
  EXPECT_NE(tight.failure.find("is uncertain by"), std::string::npos) << tight.failure;
}

// velocity_fusion: covariance weighs the motion field's velocity (its residuals' covariance)
// against the IMU-only one (WindowFrame::velocity_sigma_mps): an unknown deviation replaces it,
// a loose one nearly so, a tight one keeps the IMU's, a comparable one lands between.
TEST(HomographyInitializer, VelocityFusionWeighsTheImuVelocity) {
  test::SyntheticOptions o;
  o.noise_px = 0.5;
  o.velocity_noise_px_per_s = 3.0;
  test::SyntheticWindow s = test::makeSyntheticWindow(o);
  InitParams p = params(InitMethod::kHomography);
  p.homography_rotation = HomographyRotation::kGyro;
  const InitResult replaced = initialize(p, s.window, s.calib, kGravity);
  ASSERT_TRUE(replaced.success) << replaced.failure;
  p.velocity_fusion = VelocityFusion::kCovariance;
  const auto fusedWithSigma = [&](double sigma_mps) {
    for (WindowFrame& f : s.window) f.velocity_sigma_mps = Vec3::Constant(sigma_mps);
    const InitResult r = initialize(p, s.window, s.calib, kGravity);
    EXPECT_TRUE(r.success) << r.failure;
    return r;
  };
  const InitResult unknown = fusedWithSigma(0.0);
  const InitResult loose = fusedWithSigma(1e3);
  const InitResult tight = fusedWithSigma(1e-6);
  const InitResult between = fusedWithSigma(0.02);
  double error_replaced = 0.0;
  double error_between = 0.0;
  for (size_t k = 0; k < s.window.size(); ++k) {
    const Vec3& v_field = replaced.states[k].v_w_b;
    const Vec3& v_imu = s.window[k].state.v_w_b;
    EXPECT_EQ(unknown.states[k].v_w_b, v_field);
    EXPECT_LT((loose.states[k].v_w_b - v_field).norm(), 1e-6);
    EXPECT_LT((tight.states[k].v_w_b - v_imu).norm(), 1e-6);
    const double span = (v_field - v_imu).norm();
    const Vec3& v = between.states[k].v_w_b;
    EXPECT_GT((v - v_field).norm(), 1e-3 * span) << k;
    EXPECT_GT((v - v_imu).norm(), 1e-3 * span) << k;
    EXPECT_LT((v - v_field).norm() + (v - v_imu).norm(), 1.2 * span) << k;
    error_replaced += (v_field - s.truth[k].v_w_b).squaredNorm();
    error_between += (v - s.truth[k].v_w_b).squaredNorm();
  }
  std::printf("velocity fusion, 0.5 px: RMSE motion field %.4f, fused (IMU sigma 0.02) %.4f m/s\n",
              std::sqrt(error_replaced / s.window.size()),
              std::sqrt(error_between / s.window.size()));
}

// At a constant velocity the scale and the velocities trade off exactly: no scale.
TEST(ImuScale, ConstantVelocityDoesNotDetermineTheScale) {
  const Vec3 g_w = kGravity;
  const Vec3 v_w(0.3, -0.1, 1.0);
  const double s_true = 1.3;
  std::vector<WindowFrame> window(6);
  std::vector<Vec3> p_unit;
  std::vector<Quat> q_w_b(window.size(), Quat::Identity());
  const ImuCalibration noise;
  for (size_t k = 0; k < window.size(); ++k) {
    const double t = 0.2 * static_cast<double>(k);
    p_unit.push_back(v_w * t / s_true);
    if (k == 0) continue;
    ImuSample sample;
    sample.a_b_mps2 = -g_w;
    sample.t_ns = secondsToNs(t - 0.2);
    auto p = std::make_shared<imu::Preintegration>(sample, imu::ImuBias(), noise);
    for (int step = 1; step <= 40; ++step) {
      sample.t_ns = secondsToNs(t - 0.2 + 0.005 * step);
      p->add(sample);
    }
    window[k].imu_from_previous = p;
  }
  EXPECT_FALSE(alignScaleWithImu(p_unit, q_w_b, Vec3(0, 0, -0.08), window, {}, g_w));
}

// Per pair: the homography's inliers, its normal against eq. 4's prior (the IMU-only attitude,
// exact at frame 0 and 0.01 rad off after), the initialized rotation against the gyro's.
TEST(Initializers, PairDiagnostics) {
  const test::SyntheticWindow s = test::makeSyntheticWindow(kInstantVelocities);
  const InitResult h = initialize(params(InitMethod::kHomography), s.window, s.calib, kGravity);
  ASSERT_TRUE(h.success) << h.failure;
  ASSERT_EQ(h.pairs.size(), s.window.size() - 1);
  int inliers = 0;
  for (const PairDiagnostics& pair : h.pairs) {
    inliers += pair.homography_inliers;
    ASSERT_TRUE(pair.normal_to_prior_deg);
    EXPECT_LT(*pair.normal_to_prior_deg, 0.01 * 180.0 / M_PI + 1e-6);
    EXPECT_LT(pair.rotation_to_gyro_deg, 1e-4);
  }
  EXPECT_LT(*h.pairs[0].normal_to_prior_deg, 1e-5);
  EXPECT_GT(*h.pairs[1].normal_to_prior_deg, 0.1);
  EXPECT_EQ(inliers, h.homography_inliers);
  EXPECT_TRUE(h.scale_eq8_m && h.scale_plane_m);
  const InitResult pnp = initialize(params(InitMethod::kPnp), s.window, s.calib, kGravity);
  ASSERT_EQ(pnp.pairs.size(), s.window.size() - 1);
  for (const PairDiagnostics& pair : pnp.pairs) {
    EXPECT_EQ(pair.homography_inliers, 0);
    EXPECT_FALSE(pair.normal_to_prior_deg);
    EXPECT_LT(pair.rotation_to_gyro_deg, 1e-4);
  }
}

TEST(Initializers, FailOnTooFewFeaturesOrNoStereo) {
  test::SyntheticWindow s = test::makeSyntheticWindow({});
  std::vector<WindowFrame> few = s.window;
  few[4].features.features.resize(8);
  for (InitMethod method : {InitMethod::kHomography, InitMethod::kPnp}) {
    const InitResult r = initialize(params(method), few, s.calib, kGravity);
    EXPECT_FALSE(r.success);
    EXPECT_TRUE(r.states.empty());
    EXPECT_NE(r.failure.find(" 8 "), std::string::npos) << r.failure;
  }
  for (WindowFrame& f : s.window) {
    for (auto& obs : f.features.features) obs.right.reset();
  }
  for (InitMethod method : {InitMethod::kHomography, InitMethod::kPnp}) {
    const InitResult r = initialize(params(method), s.window, s.calib, kGravity);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.failure.find("PnP failed on 0"), std::string::npos) << r.failure;
  }
}

TEST(HomographyInitializer, FallsBackToImuVelocityWithoutTrackedFeatures) {
  test::SyntheticWindow s = test::makeSyntheticWindow({});
  for (auto& obs : s.window[2].features.features) obs.age = 1;
  // No IMU over keyframe 5's feature interval (the buffer did not cover it).
  s.window[5].imu_over_feature_interval.reset();
  const InitResult r = initialize(params(InitMethod::kHomography), s.window, s.calib, kGravity);
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_EQ(r.imu_velocity_frames, 2);
  EXPECT_EQ(r.states[2].v_w_b, s.window[2].state.v_w_b);
  EXPECT_EQ(r.states[5].v_w_b, s.window[5].state.v_w_b);
  EXPECT_NE(r.states[4].v_w_b, s.window[4].state.v_w_b);
}

TEST(Initializers, ProgrammingErrorsThrow) {
  const test::SyntheticWindow s = test::makeSyntheticWindow({});
  const std::vector<WindowFrame> one(s.window.begin(), s.window.begin() + 1);
  EXPECT_THROW(initialize(InitParams(), one, s.calib, kGravity), std::invalid_argument);
  std::vector<WindowFrame> missing = s.window;
  missing[3].imu_from_previous.reset();
  EXPECT_THROW(initialize(InitParams(), missing, s.calib, kGravity), std::invalid_argument);
  std::vector<WindowFrame> unordered = s.window;
  std::swap(unordered[2], unordered[3]);
  EXPECT_THROW(initialize(InitParams(), unordered, s.calib, kGravity), std::invalid_argument);
}

}  // namespace
}  // namespace hvio::init
