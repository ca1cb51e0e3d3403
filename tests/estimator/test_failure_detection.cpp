// Each failure check of the VIO phase on hand-made states: a healthy step passes, one value just
// past its limit fails with exactly its reason, one just inside passes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <string>

#include "estimator/failure_detection.h"
#include "io/config.h"
#include "test_utils.h"

namespace hvio::estimator {
namespace {

using Reasons = std::vector<FailureReason>;

// A hovering state 5 m up with plausible biases, and a healthy solve.
NavState hover() {
  NavState s;
  s.t_ns = 1'000'000'000;
  s.p_w_b = Vec3(1.0, 2.0, 5.0);
  s.q_w_b = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  s.v_w_b = Vec3(0.5, 0.0, 0.1);
  s.bias_gyro_radps = Vec3(0.002, -0.001, 0.003);
  s.bias_accel_mps2 = Vec3(0.05, 0.02, -0.03);
  return s;
}

backend::SolveStats healthySolve() {
  backend::SolveStats solve;
  solve.features = 120;
  solve.solution_usable = true;
  return solve;
}

// The state 50 ms after hover(), moved by its speed.
NavState next(const NavState& s) {
  NavState n = s;
  n.t_ns += 50'000'000;
  n.p_w_b += 0.05 * s.v_w_b;
  return n;
}

Reasons check(const NavState& current, const backend::SolveStats& solve = healthySolve(),
              const FailureParams& params = FailureParams()) {
  FailureDetector detector(params);
  return detector.check(hover(), current, solve);
}

TEST(FailureDetector, AHealthyStepPasses) { EXPECT_EQ(check(next(hover())), Reasons()); }

TEST(FailureDetector, NonFiniteStates) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  NavState s = next(hover());
  s.p_w_b.x() = nan;
  EXPECT_EQ(check(s), Reasons{FailureReason::kNonFinite});
  s = next(hover());
  s.q_w_b.coeffs()(3) = nan;
  EXPECT_EQ(check(s), Reasons{FailureReason::kNonFinite});
  s = next(hover());
  s.v_w_b.z() = inf;
  EXPECT_EQ(check(s), Reasons{FailureReason::kNonFinite});
  s = next(hover());
  s.bias_gyro_radps.y() = -inf;
  EXPECT_EQ(check(s), Reasons{FailureReason::kNonFinite});
  s = next(hover());
  s.bias_accel_mps2.x() = nan;
  EXPECT_EQ(check(s), Reasons{FailureReason::kNonFinite});
}

TEST(FailureDetector, BiasNorms) {
  const FailureParams p;
  NavState s = next(hover());
  // The norm, not a component: each component is below the limit.
  s.bias_accel_mps2 = Vec3::Constant(1.01 * p.max_accel_bias_mps2 / std::sqrt(3.0));
  EXPECT_EQ(check(s), Reasons{FailureReason::kAccelBias});
  s.bias_accel_mps2 = Vec3::Constant(0.99 * p.max_accel_bias_mps2 / std::sqrt(3.0));
  EXPECT_EQ(check(s), Reasons());
  s = next(hover());
  s.bias_gyro_radps = Vec3::Constant(1.01 * p.max_gyro_bias_radps / std::sqrt(3.0));
  EXPECT_EQ(check(s), Reasons{FailureReason::kGyroBias});
  s.bias_gyro_radps = Vec3::Constant(0.99 * p.max_gyro_bias_radps / std::sqrt(3.0));
  EXPECT_EQ(check(s), Reasons());
}

TEST(FailureDetector, PositionJumpAndSpeed) {
  const FailureParams p;
  NavState s = next(hover());
  s.p_w_b = hover().p_w_b + Vec3(0.0, -1.01 * p.max_position_jump_m, 0.0);
  EXPECT_EQ(check(s), Reasons{FailureReason::kPositionJump});
  s.p_w_b = hover().p_w_b + Vec3(0.0, -0.99 * p.max_position_jump_m, 0.0);
  EXPECT_EQ(check(s), Reasons());
  s = next(hover());
  s.v_w_b = Vec3(0.0, 0.6, -0.8) * 1.01 * p.max_speed_mps;
  EXPECT_EQ(check(s), Reasons{FailureReason::kSpeed});
  s.v_w_b = Vec3(0.0, 0.6, -0.8) * 0.99 * p.max_speed_mps;
  EXPECT_EQ(check(s), Reasons());
}

TEST(FailureDetector, SeveralReasonsAtOnce) {
  const FailureParams p;
  NavState s = next(hover());
  s.v_w_b = Vec3(2.0 * p.max_speed_mps, 0.0, 0.0);
  s.bias_gyro_radps = Vec3(0.0, 0.0, 2.0 * p.max_gyro_bias_radps);
  backend::SolveStats failed = healthySolve();
  failed.solution_usable = false;
  EXPECT_EQ(check(s, failed), (Reasons{FailureReason::kSolveFailed, FailureReason::kGyroBias,
                                       FailureReason::kSpeed}));
}

TEST(FailureDetector, FailedSolve) {
  backend::SolveStats solve = healthySolve();
  solve.solution_usable = false;
  EXPECT_EQ(check(next(hover()), solve), Reasons{FailureReason::kSolveFailed});
}

// Lost only after lost_frames consecutive frames below the feature count; a good frame in
// between starts the count again, and so does reset().
TEST(FailureDetector, LostFeaturesNeedConsecutiveFrames) {
  FailureParams p;
  p.lost_frames = 3;
  FailureDetector detector(p);
  backend::SolveStats few = healthySolve();
  few.features = p.min_tracked_features - 1;
  backend::SolveStats enough = healthySolve();
  enough.features = p.min_tracked_features;
  const NavState s0 = hover();
  const NavState s1 = next(s0);
  EXPECT_EQ(detector.check(s0, s1, few), Reasons());
  EXPECT_EQ(detector.check(s0, s1, few), Reasons());
  EXPECT_EQ(detector.check(s0, s1, enough), Reasons());
  EXPECT_EQ(detector.check(s0, s1, few), Reasons());
  EXPECT_EQ(detector.check(s0, s1, few), Reasons());
  EXPECT_EQ(detector.check(s0, s1, few), Reasons{FailureReason::kLostFeatures});
  // Still lost on the next frame if nobody resets.
  EXPECT_EQ(detector.check(s0, s1, few), Reasons{FailureReason::kLostFeatures});
  detector.reset();
  EXPECT_EQ(detector.check(s0, s1, few), Reasons());
}

// lost_frames = 0 (the default): however long the features stay lost, that alone is no failure.
TEST(FailureDetector, LostFeaturesAloneNeverFailByDefault) {
  FailureDetector detector{FailureParams()};
  backend::SolveStats none = healthySolve();
  none.features = 0;
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(detector.check(hover(), next(hover()), none), Reasons());
}

TEST(FailureDetector, ReasonNamesAreDistinct) {
  std::set<std::string> names;
  for (FailureReason r : kFailureReasons) names.insert(failureReasonName(r));
  EXPECT_EQ(names.size(), kFailureReasons.size());
  EXPECT_STREQ(failureReasonName(FailureReason::kLostFeatures), "lost_features");
}

FailureParams load(const std::string& yaml) {
  const Config config = Config::fromString(yaml, "failure.yaml");
  const FailureParams p = loadFailureParams(config.root().child("failure"));
  config.checkAllKeysUsed();
  return p;
}

TEST(FailureParams, LoadsEveryKey) {
  const FailureParams p = load(
      "failure: {enabled: false, min_tracked_features: 7, max_accel_bias_mps2: 1.5, "
      "max_gyro_bias_radps: 0.5, max_position_jump_m: 2.0, max_speed_mps: 9.0, lost_frames: 4, "
      "reinit_method: homography}");
  EXPECT_FALSE(p.enabled);
  EXPECT_EQ(p.min_tracked_features, 7);
  EXPECT_EQ(p.max_accel_bias_mps2, 1.5);
  EXPECT_EQ(p.max_gyro_bias_radps, 0.5);
  EXPECT_EQ(p.max_position_jump_m, 2.0);
  EXPECT_EQ(p.max_speed_mps, 9.0);
  EXPECT_EQ(p.lost_frames, 4);
  EXPECT_EQ(p.reinit_method, init::InitMethod::kHomography);
}

TEST(FailureParams, ReinitMethodDefaultsToPnp) {
  EXPECT_EQ(load("failure: {}").reinit_method, init::InitMethod::kPnp);
  EXPECT_EQ(load("failure: {reinit_method: pnp}").reinit_method, init::InitMethod::kPnp);
  // "same": no method of its own, the pipeline takes init.method.
  EXPECT_EQ(load("failure: {reinit_method: same}").reinit_method, std::nullopt);
}

TEST(FailureParams, BadValuesNameTheKey) {
  for (const char* key :
       {"min_tracked_features: -1", "max_accel_bias_mps2: 0", "max_gyro_bias_radps: -1",
        "max_position_jump_m: 0", "max_speed_mps: 0", "lost_frames: -1", "enabled: maybe",
        "reinit_method: vins", "reinit_method: 3"}) {
    const InputError e =
        test::expectInputError([&] { load(std::string("failure: {") + key + "}"); });
    EXPECT_EQ(e.field(), "failure." + std::string(key).substr(0, std::string(key).find(':')))
        << key;
  }
}

}  // namespace
}  // namespace hvio::estimator
