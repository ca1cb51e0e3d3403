// The IMU-only phase's answers to "state at frame time t": before the first sample, between
// samples (interpolated), while the alignment is still collecting, and after the last sample.
#include <gtest/gtest.h>

#include "estimator/imu_only_phase.h"
#include "imu/analytic_trajectory.h"

namespace hvio::estimator {
namespace {

constexpr int64_t kT0Ns = 5'000'000'000'000;
constexpr double kRateHz = 200.0;

TEST(ImuOnlyPhase, AnswersEveryRequestInOrder) {
  const test::AnalyticTrajectory traj;
  // 1 s at rest, then 1 s of motion.
  const std::vector<ImuSample> s = traj.samples(-1.0, 1.0, kRateHz, kT0Ns);
  imu::ImuParams params;
  params.static_duration_s = 0.9;  // only rest samples: the motion starts with a step at t = 0
  ImuOnlyPhase phase(params);
  phase.requestState(kT0Ns - 1'000'000);  // before the first sample
  std::vector<int64_t> requested = {kT0Ns - 1'000'000};
  for (const ImuSample& sample : s) {
    phase.addImu(sample);
    // A frame every 50 ms, 2.5 ms after an IMU sample: interpolated.
    if ((sample.t_ns - kT0Ns) % 50'000'000 == 0) {
      requested.push_back(sample.t_ns + 2'500'000);
      phase.requestState(requested.back());
    }
  }
  requested.push_back(s.back().t_ns + 20'000'000);  // after the last sample
  phase.requestState(requested.back());
  EXPECT_EQ(phase.finish(), 2u);  // the last two requests had no later IMU sample
  const std::vector<NavState> states = phase.takeStates();
  ASSERT_EQ(states.size(), requested.size());
  for (size_t k = 0; k < states.size(); ++k) EXPECT_EQ(states[k].t_ns, requested[k]);
  ASSERT_TRUE(phase.alignment().has_value());
  EXPECT_TRUE(phase.alignment()->at_rest);
  // Requests answered during the rest second stay at the origin (noise-free data).
  EXPECT_LT(states[1].p_w_b.norm(), 1e-6);
  // An interpolated state in the motion agrees with the truth rotated into the aligned world.
  const Mat3 M = phase.alignment()->state.q_w_b.toRotationMatrix() *
                 test::AnalyticTrajectory::startAttitude().toRotationMatrix().transpose();
  const size_t k = states.size() - 3;  // 0.9025 s into the motion
  const double t = nsToSeconds(states[k].t_ns - kT0Ns) - 1.0;
  // The acceleration steps from 0 to |a(0)| = 1.17 m/s^2 at t = 0, which the mid-point rule
  // spreads over one 5 ms step: 0.5 |a(0)| dt = 3 mm/s of velocity error, 2.6 mm of position
  // after 0.9 s; the smooth part adds well under 0.1 mm. Bounds: 5 mm(/s).
  EXPECT_LT((states[k].p_w_b - M * traj.position(t)).norm(), 5e-3);
  EXPECT_LT((states[k].v_w_b - M * traj.velocity(t)).norm(), 5e-3);
}

TEST(ImuOnlyPhase, ShortDataAlignsOnWhatThereIs) {
  const test::AnalyticTrajectory traj;
  ImuOnlyPhase phase{imu::ImuParams()};
  for (const ImuSample& sample : traj.samples(-1.0, -0.5, kRateHz, kT0Ns)) phase.addImu(sample);
  phase.requestState(kT0Ns + 100'000'000);
  EXPECT_FALSE(phase.alignment().has_value());
  phase.finish();
  EXPECT_TRUE(phase.alignment().has_value());
  EXPECT_EQ(phase.takeStates().size(), 1u);
}

}  // namespace
}  // namespace hvio::estimator
