// ImuBuffer: interpolation at arbitrary times, pre-integration between frame times equal to the
// pre-integration of the same samples done by hand, the coverage checks and dropping old samples.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "imu/analytic_trajectory.h"
#include "imu/imu_buffer.h"
#include "imu/propagation.h"

namespace hvio::imu {
namespace {

constexpr int64_t kT0Ns = 1'000'000'000'000'000;
constexpr int64_t kStepNs = 5'000'000;  // 200 Hz

std::vector<ImuSample> samples() {
  return test::AnalyticTrajectory().samples(0.0, 2.0, 200.0, kT0Ns);
}

TEST(ImuBuffer, InterpolatesBetweenSamples) {
  ImuBuffer buffer;
  const std::vector<ImuSample> s = samples();
  for (const ImuSample& sample : s) buffer.add(sample);
  const int64_t t_ns = s[10].t_ns + kStepNs / 4;
  const ImuSample expected = interpolateImu(s[10], s[11], t_ns);
  const ImuSample got = buffer.at(t_ns);
  EXPECT_EQ(got.t_ns, t_ns);
  EXPECT_TRUE(got.w_b_radps.isApprox(expected.w_b_radps));
  EXPECT_TRUE(got.a_b_mps2.isApprox(expected.a_b_mps2));
  EXPECT_TRUE(buffer.at(s[20].t_ns).a_b_mps2.isApprox(s[20].a_b_mps2));
}

TEST(ImuBuffer, IntegratesLikeTheSamplesByHand) {
  ImuBuffer buffer;
  const std::vector<ImuSample> s = samples();
  for (const ImuSample& sample : s) buffer.add(sample);
  const int64_t t0_ns = s[10].t_ns + kStepNs / 2;
  const int64_t t1_ns = s[50].t_ns + kStepNs / 3;
  const ImuBias bias{Vec3(0.01, -0.02, 0.005), Vec3(0.1, 0.0, -0.05)};
  const ImuCalibration noise;
  Preintegration by_hand(interpolateImu(s[10], s[11], t0_ns), bias, noise);
  for (size_t k = 11; k <= 50; ++k) by_hand.add(s[k]);
  by_hand.add(interpolateImu(s[50], s[51], t1_ns));

  const Preintegration got = buffer.integrate(t0_ns, t1_ns, bias, noise);
  EXPECT_EQ(got.tStartNs(), t0_ns);
  EXPECT_EQ(got.tEndNs(), t1_ns);
  EXPECT_NEAR(got.dtSeconds(), by_hand.dtSeconds(), 1e-12);
  EXPECT_TRUE(got.deltaP().isApprox(by_hand.deltaP(), 1e-12));
  EXPECT_TRUE(got.deltaV().isApprox(by_hand.deltaV(), 1e-12));
  EXPECT_TRUE(got.deltaQ().isApprox(by_hand.deltaQ(), 1e-12));
  EXPECT_TRUE(got.covariance().isApprox(by_hand.covariance(), 1e-9));
}

TEST(ImuBuffer, IntegratesBetweenExactSampleTimes) {
  ImuBuffer buffer;
  const std::vector<ImuSample> s = samples();
  for (const ImuSample& sample : s) buffer.add(sample);
  const Preintegration got = buffer.integrate(s[3].t_ns, s[4].t_ns, ImuBias{}, ImuCalibration{});
  EXPECT_NEAR(got.dtSeconds(), 0.005, 1e-12);
}

// A constant rate plus a 50 Hz oscillation over a whole number of its periods: the mean rate is
// the constant one, while the rate at an instant is off by up to the oscillation's amplitude.
TEST(ImuBuffer, MeanRateAveragesAnOscillationOut) {
  ImuBuffer buffer;
  const Vec3 w_radps(0.2, -0.1, 0.3);
  const double amplitude_radps = 0.5;
  for (int k = 0; k <= 1000; ++k) {
    const double t_s = 0.0005 * k;  // 2 kHz: the mid-point rule follows the oscillation
    ImuSample s;
    s.t_ns = kT0Ns + k * 500'000;
    s.w_b_radps = w_radps + Vec3::UnitX() * amplitude_radps * std::sin(2.0 * M_PI * 50.0 * t_s);
    buffer.add(s);
  }
  // 0.1 s = 5 periods. Bound: the non-commutativity of the rotations (|w| * amplitude / (2 pi
  // 50 Hz) ~ 6e-4 rad/s) and the mid-point error, 3e-3.
  const Vec3 mean = buffer.meanRateRadps(kT0Ns + 100'000'000, kT0Ns + 200'000'000);
  EXPECT_LT((mean - w_radps).norm(), 3e-3);
}

TEST(ImuBuffer, RejectsOutOfOrderAndUncoveredRequests) {
  ImuBuffer buffer;
  const std::vector<ImuSample> s = samples();
  buffer.add(s[5]);
  EXPECT_THROW(buffer.add(s[5]), std::invalid_argument);
  EXPECT_THROW(buffer.add(s[4]), std::invalid_argument);
  buffer.add(s[6]);
  EXPECT_TRUE(buffer.covers(s[5].t_ns, s[6].t_ns));
  EXPECT_FALSE(buffer.covers(s[4].t_ns, s[6].t_ns));
  EXPECT_THROW(buffer.at(s[7].t_ns), std::invalid_argument);
  EXPECT_THROW(buffer.integrate(s[5].t_ns, s[7].t_ns, ImuBias{}, ImuCalibration{}),
               std::invalid_argument);
  EXPECT_THROW(buffer.integrate(s[6].t_ns, s[5].t_ns, ImuBias{}, ImuCalibration{}),
               std::invalid_argument);
}

TEST(ImuBuffer, DropBeforeKeepsWhatIsNeeded) {
  ImuBuffer buffer;
  const std::vector<ImuSample> s = samples();
  for (const ImuSample& sample : s) buffer.add(sample);
  const int64_t t_ns = s[30].t_ns + kStepNs / 2;
  buffer.dropBefore(t_ns);
  EXPECT_EQ(buffer.firstTimeNs(), s[30].t_ns);
  EXPECT_TRUE(buffer.covers(t_ns, s.back().t_ns));
  EXPECT_NO_THROW(buffer.at(t_ns));
}

}  // namespace
}  // namespace hvio::imu
